#include "usolver/fit/guide_joints.hpp"

#include <cmath>
#include <limits>

#include "usolver/core/errors.hpp"
#include "usolver/fit/rigid_pose.hpp"
#include "usolver/motion/joint_values.hpp"

namespace usolver::fit {

std::vector<float> guide_joints_of_poses(const KinematicBody& templ, int frames, std::vector<float>& poses) {
  const std::size_t J = static_cast<std::size_t>(templ.joints()), V = motion::kJointValues;
  if (poses.size() != static_cast<std::size_t>(frames) * J * V)
    throw BadInputError("guides: " + std::to_string(poses.size()) + " pose values, expected " + std::to_string(frames) + " frames of " +
                        std::to_string(J) + " joints * 9");
  RigidPoseFitter rigid(templ.parents, templ.bone_mm);
  std::vector<float> joints(static_cast<std::size_t>(frames) * J * 3);
  for (std::size_t f = 0; f < static_cast<std::size_t>(frames); ++f) {
    float* y = poses.data() + f * J * V;
    const bool fitted = rigid.fit(y);
    for (std::size_t j = 0; j < J; ++j)
      for (std::size_t k = 0; k < 3; ++k)
        joints[(f * J + j) * 3 + k] = fitted ? y[j * V + 6 + k] : std::numeric_limits<float>::quiet_NaN();
  }
  return joints;
}

std::vector<float> streamed_poses(const network::StreamingModel& model, const float* xyz_mm, const std::uint8_t* observed, int frames) {
  const std::size_t M = model.info().markers.size(), Y = model.info().joints.size() * motion::kJointValues;
  network::StreamState stream(model);
  std::vector<float> poses(static_cast<std::size_t>(frames) * Y), back(Y);
  for (std::size_t f = 0; f < static_cast<std::size_t>(frames); ++f)
    network::solve_next_frame(model, stream, xyz_mm + f * M * 3, observed + f * M, poses.data() + f * Y);
  // Backwards too, averaged (the 6D too: the rigid fit orthonormalises it): a stream's first
  // frames are its worst, and the two directions' errors are partly independent. On the real
  // takes this brings ik --calibrate from 18.2 / 49.6 / 26.7 mm to 17.7 / 45.9 / 25.8
  // (usolver-eval --solver ik --actor-error, 2026-12-23).
  network::StreamState reverse(model);
  for (std::size_t f = static_cast<std::size_t>(frames); f-- > 0;) {
    network::solve_next_frame(model, reverse, xyz_mm + f * M * 3, observed + f * M, back.data());
    for (std::size_t i = 0; i < Y; ++i) poses[f * Y + i] = 0.5f * (poses[f * Y + i] + back[i]);
  }
  return poses;
}

std::vector<float> streamed_guide_joints(const network::StreamingModel& model, const KinematicBody& templ, const float* xyz_mm,
                                         const std::uint8_t* observed, int frames) {
  const network::ModelInfo& info = model.info();
  if (static_cast<int>(info.markers.size()) != templ.markers() || static_cast<int>(info.joints.size()) != templ.joints())
    throw BadInputError("guides: the model has " + std::to_string(info.markers.size()) + " markers and " + std::to_string(info.joints.size()) +
                        " joints, expected the template's " + std::to_string(templ.markers()) + " and " + std::to_string(templ.joints()));
  std::vector<float> poses = streamed_poses(model, xyz_mm, observed, frames);
  return guide_joints_of_poses(templ, frames, poses);
}

}  // namespace usolver::fit
