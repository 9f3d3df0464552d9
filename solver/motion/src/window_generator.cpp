#include "usolver/motion/window_generator.hpp"

#include <cmath>
#include <limits>

#include "usolver/motion/joint_values.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::motion {

WindowGenerator::WindowGenerator(const MotionLibrary& library, Split split, const MarkerLayout& layout,
                                 WindowConfig config)
    : library_(library), layout_(layout), bound_(bind_layout(layout, library.profile.joints)), config_(config) {
  for (int t = 0; t < static_cast<int>(library.takes.size()); ++t) {
    const ProfileTake& take = library.takes[t];
    if (take.split != split) continue;
    for (int s = 0; s + config.frames <= take.frame_count(); s += config.stride) catalogue_.emplace_back(t, s);
  }
  if (catalogue_.empty())
    throw BadInputError(std::string("no ") + to_string(split) + " take has " + std::to_string(config.frames) + " frames");
  // Swap partners: the nearest other marker on the first take's skeleton at rest.
  const ProfileTake& first = library.takes[catalogue_[0].first];
  std::vector<Vec3> rest(first.offsets_mm.size());
  for (std::size_t j = 0; j < rest.size(); ++j)
    rest[j] = (j == 0 ? Vec3::Zero() : rest[first.parents[j]]) + first.offsets_mm[j];
  for (int m = 0; m < bound_.size(); ++m) {
    double best = std::numeric_limits<double>::infinity();
    int partner = m;
    for (int n = 0; n < bound_.size(); ++n) {
      const double d = (rest[bound_.joint[m]] + bound_.offset_mm[m] - rest[bound_.joint[n]] - bound_.offset_mm[n]).norm();
      if (n != m && d < best) best = d, partner = n;
    }
    neighbour_.push_back(partner);
  }
}

void WindowGenerator::generate(std::uint64_t index, WindowSample& out) const {
  Rng rng(config_.seed, index);
  const std::size_t pick = config_.shuffle ? static_cast<std::size_t>(rng.next() % catalogue_.size())
                                           : static_cast<std::size_t>(index % catalogue_.size());
  const auto [take_index, start] = catalogue_[pick];
  const ProfileTake& take = library_.takes[take_index];
  const int T = config_.frames, M = bound_.size(), J = joints();
  out.frames = T, out.markers = M, out.joints = J, out.take = take_index, out.start = start;
  out.x.resize(static_cast<std::size_t>(T) * M * 3);
  out.clean.resize(out.x.size());
  out.observed.resize(static_cast<std::size_t>(T) * M);
  out.y.resize(static_cast<std::size_t>(T) * J * 9);
  out.marker_offsets_mm.resize(static_cast<std::size_t>(M) * 3);

  const SubjectSample subject =
      config_.randomize ? sample_subject(config_.randomization, layout_, bound_, take.offsets_mm, take.parents, rng)
                        : reference_subject(layout_, J);
  // Placement: turn about Z through the first frame's root, then move it into the volume.
  Mat3 Rz = Mat3::Identity();
  Vec3 centre = take.root_mm[start].cast<double>() * subject.root_scale, shift = Vec3::Zero();
  centre.z() = 0;
  if (config_.randomize) {
    const auto& r = config_.randomization;
    if (r.random_heading) Rz = Eigen::AngleAxisd(rng.uniform(0, 2 * M_PI), Vec3::UnitZ()).toRotationMatrix();
    shift = Vec3(rng.uniform(-r.volume_half_mm, r.volume_half_mm), rng.uniform(-r.volume_half_mm, r.volume_half_mm), 0) - centre;
  }
  // Limbs turned into poses no take holds: per joint a local rotation (identity for most).
  // Drawn from a stream of their own, so the rest of a seed's window stays as it was.
  std::vector<Mat3> turn;
  if (config_.randomize && config_.randomization.limb_rotation_deg > 0) {
    Rng limb_rng(config_.seed ^ 0x6c696d6273ull, index);
    turn.assign(J, Mat3::Identity());
    for (int j = 0; j < J; ++j) {
      const std::string& name = library_.profile.joints[j];
      const double most = name.find("humerus") != std::string::npos ? 1.0 : name.find("femur") != std::string::npos ? 0.5 : 0.0;
      if (most == 0) continue;
      const Vec3 axis = Vec3(limb_rng.normal(), limb_rng.normal(), limb_rng.normal()).normalized();
      turn[j] = Eigen::AngleAxisd(limb_rng.uniform(0, most * config_.randomization.limb_rotation_deg * M_PI / 180), axis).toRotationMatrix();
    }
  }
  std::vector<Mat3> R, local;
  std::vector<Vec3> p;
  for (int t = 0; t < T; ++t) {
    profile_pose(take, start + t, subject.offset_scale.data(), subject.root_scale, R, p);
    if (!turn.empty()) {  // forward kinematics again with the turned local rotations
      local.resize(J);
      for (int j = 0; j < J; ++j) local[j] = j == 0 ? R[0] : Mat3(R[take.parents[j]].transpose() * R[j]);
      for (int j = 1; j < J; ++j) {
        const int parent = take.parents[j];
        R[j] = R[parent] * local[j] * turn[j];
        p[j] = p[parent] + R[parent] * (take.offsets_mm[j] * subject.offset_scale[j]);
      }
    }
    float* y = out.y.data() + static_cast<std::size_t>(t) * J * 9;
    for (int j = 0; j < J; ++j) {
      R[j] = Rz * R[j];
      p[j] = Rz * (p[j] - centre) + centre + shift;
      write_joint_values(R[j], p[j], y + j * kJointValues);
    }
    float* c = out.clean.data() + static_cast<std::size_t>(t) * M * 3;
    for (int m = 0; m < M; ++m) {
      const int j = bound_.joint[m];
      const Vec3 x = p[j] + R[j] * subject.marker_offset_mm[m];
      for (int k = 0; k < 3; ++k) c[m * 3 + k] = static_cast<float>(x[k]);
    }
  }
  for (int m = 0; m < M; ++m)
    for (int k = 0; k < 3; ++k) out.marker_offsets_mm[m * 3 + k] = static_cast<float>(subject.marker_offset_mm[m][k]);
  out.bone_offsets_mm.assign(static_cast<std::size_t>(J) * 3, 0.0f);
  for (int j = 1; j < J; ++j)
    for (int k = 0; k < 3; ++k) out.bone_offsets_mm[j * 3 + k] = static_cast<float>(take.offsets_mm[j][k] * subject.offset_scale[j]);
  out.x = out.clean;
  corrupt_markers(config_.corruption, rng, T, M, neighbour_, out.x.data(), out.observed.data());
  tell_actor(rng, out);
}

void WindowGenerator::tell_actor(Rng& rng, WindowSample& out) const {
  // Drawn after the corruption, so the markers of a seed are the same whatever the actor input.
  const ActorInputConfig& a = config_.actor;
  const int M = bound_.size(), J = joints();
  const bool told_template = !a.template_bones_mm.empty() && rng.uniform(0, 1) < a.template_fraction;
  out.actor_marker_mm.resize(static_cast<std::size_t>(M) * 3);
  out.actor_bone_mm.resize(static_cast<std::size_t>(J) * 3);
  for (int m = 0; m < M; ++m)
    for (int k = 0; k < 3; ++k)
      out.actor_marker_mm[m * 3 + k] = told_template ? static_cast<float>(bound_.offset_mm[m][k])
                                                     : out.marker_offsets_mm[m * 3 + k] + static_cast<float>(a.marker_sigma_mm * rng.normal());
  for (int j = 0; j < J; ++j)
    for (int k = 0; k < 3; ++k)
      out.actor_bone_mm[j * 3 + k] = j == 0 ? 0.0f
                                     : told_template ? static_cast<float>(a.template_bones_mm[j][k])
                                                     : out.bone_offsets_mm[j * 3 + k] + static_cast<float>(a.bone_sigma_mm * rng.normal());
}

WindowSample synthesize_take(const ProfileTake& take, const SkeletonProfile& profile, const MarkerLayout& layout,
                             std::uint64_t seed, bool randomize, const CorruptionConfig& corruption, double limb_rotation_deg) {
  MotionLibrary one;
  one.profile = profile;
  one.takes = {take};
  one.takes[0].split = Split::train;
  WindowConfig config;
  config.frames = take.frame_count();
  config.seed = seed;
  config.shuffle = false;
  config.randomize = randomize;
  config.corruption = corruption;
  config.randomization.limb_rotation_deg = limb_rotation_deg;
  WindowSample s;
  WindowGenerator(one, Split::train, layout, config).generate(0, s);
  return s;
}

}  // namespace usolver::motion
