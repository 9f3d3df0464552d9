#pragma once
// What the streaming solver (libusolver.so) and the window solver (libusolver_window.so) share:
// network output -> PoseFrame (also the engine's RigidOutput), the model's skeleton, a one-line
// description. Internal.
#include <string>
#include <vector>

#include "usolver/motion/joint_values.hpp"
#include "usolver/network/model_info.hpp"
#include "usolver/solver/pose_solver.hpp"

namespace usolver::detail {

using motion::Mat3;
using motion::Vec3;

inline Quatf to_quat(const Mat3& R) {
  const auto q = motion::matrix_to_quaternion(R);
  return {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
}
inline Vec3f to_vec(const Vec3& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())}; }

// One frame's network output (J * 9: 6D of R_WJ, p_WJ in mm) -> a PoseFrame's joints, global
// from the network and local derived from them along the skeleton's parents.
class PoseWriter {
 public:
  explicit PoseWriter(std::vector<std::int16_t> parents)
      : parents_(std::move(parents)), R_(parents_.size()), p_(parents_.size()) {}
  /// observed_fraction: the share of the frame's markers that were measured (0..1).
  void write(const float* y, float observed_fraction, PoseFrame& out) {
    write_joints(y, out);
    out.confidence.assign(parents_.size(), observed_fraction);
    out.quality = observed_fraction;
  }
  /// The joints alone (all four fields of each), confidence and quality left as they are.
  void write_joints(const float* y, PoseFrame& out) {
    const int J = static_cast<int>(parents_.size());
    out.joints.resize(J);
    for (int j = 0; j < J; ++j) {
      const float* v = y + static_cast<std::size_t>(j) * motion::kJointValues;
      R_[j] = motion::joint_rotation(v);
      p_[j] = motion::joint_position_mm(v);
      const int parent = parents_[j];
      const Mat3 local = parent < 0 ? R_[j] : Mat3(R_[parent].transpose() * R_[j]);
      const Vec3 t = parent < 0 ? p_[j] : Vec3(R_[parent].transpose() * (p_[j] - p_[parent]));
      out.joints[j] = {to_quat(local), to_vec(t), to_quat(R_[j]), to_vec(p_[j])};
    }
  }

 private:
  std::vector<std::int16_t> parents_;
  std::vector<Mat3> R_;
  std::vector<Vec3> p_;
};

inline float observed_fraction(const std::uint8_t* observed, int markers) {
  int n = 0;
  for (int m = 0; m < markers; ++m) n += observed[m] != 0;
  return markers ? static_cast<float>(n) / static_cast<float>(markers) : 0.f;
}

inline SkeletonDefinition skeleton_of(const network::ModelInfo& i) {
  SkeletonDefinition s;
  s.solver = "usolver";
  s.joint_names = i.joints;
  for (int j = 0; j < i.config.joints; ++j) {
    s.parents.push_back(static_cast<std::int16_t>(i.parents[j]));
    s.rest_offsets.push_back({i.rest_offsets_mm[j * 3], i.rest_offsets_mm[j * 3 + 1], i.rest_offsets_mm[j * 3 + 2]});
  }
  return s;
}

inline std::string describe(const network::NetworkConfig& c) {
  return c.causal ? "streaming U-Solver network (causal; d_model " + std::to_string(c.d_model) + ", lookback " +
                        std::to_string(c.lookback) + " frames, L " + std::to_string(c.stages) + ")"
                  : "U-Solver network (d_model " + std::to_string(c.d_model) + ", T " + std::to_string(c.frames) + ", L " +
                        std::to_string(c.stages) + ")";
}

}  // namespace usolver::detail
