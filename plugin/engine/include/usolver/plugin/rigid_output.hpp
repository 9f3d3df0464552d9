#pragma once
// One rigid skeleton per subject on the wire: before a pose is published, its joints are made
// forward kinematics of its rotations on the bones of the skeleton the subject's receivers were
// sent (fit::RigidPoseFitter), so an engine applying the local rotations to those rest offsets
// lands where the published positions are.
#include <vector>

#include "usolver/fit/rigid_pose.hpp"
#include "usolver/solver/detail/network_pose.hpp"
#include "usolver/wire/pose_frame.hpp"
#include "usolver/wire/skeleton_definition.hpp"

namespace usolver {

/// pose's joints (mm, W) in the window Y layout, joints * 9 floats into y: 6D of R_WJ, then p_WJ.
void pose_values(const PoseFrame& pose, float* y) noexcept;

class RigidOutput {
 public:
  /// skeleton: a raw one (mm, capture frame W) whose rest_offsets are the subject's bones.
  explicit RigidOutput(const SkeletonDefinition& skeleton, fit::RigidOptions options = {});
  /// pose: raw (mm, W), of that skeleton's joints. Its global rotations and positions are the
  /// fit's targets; all four fields of every joint are rewritten (local translation = the bone).
  /// Confidence and quality are kept. No allocation; a pose of another size is left as it is.
  void apply(PoseFrame& pose) noexcept;

 private:
  fit::RigidPoseFitter fitter_;
  detail::PoseWriter writer_;  // the fitted y back into the pose, as the network solvers write theirs
  std::vector<float> y_;       // joints * 9, the window Y layout
};

}  // namespace usolver
