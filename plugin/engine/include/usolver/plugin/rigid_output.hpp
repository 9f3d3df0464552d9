#pragma once
// One rigid skeleton per subject on the wire: before a pose is published, its joints are made
// forward kinematics of its rotations on the bones of the skeleton the subject's receivers were
// sent (fit::RigidPoseFitter), so an engine applying the local rotations to those rest offsets
// lands where the published positions are. With the subject's actor, the pose is also refined
// against the frame's markers on the actor's body (fit::KinematicFitter::refine), as usolver-solve's
// default refines a take.
#include <cstdint>
#include <optional>
#include <vector>

#include "usolver/fit/kinematic_fit.hpp"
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
  /// And refined on `actor`'s body, whose bones are skeleton's and whose markers are the solver's
  /// slots: each pose is moved onto its frame's markers, its rotations held where they say nothing.
  RigidOutput(const SkeletonDefinition& skeleton, const fit::KinematicBody& actor);
  /// pose: raw (mm, W), of that skeleton's joints. Refined against positions_mm (markers * 3, mm,
  /// W) where observed, when there is an actor, markers are given and enough of them are seen;
  /// otherwise its global rotations and positions are the rigid fit's targets. All four fields of
  /// every joint are rewritten (local translation = the bone); confidence and quality are kept.
  /// No allocation; a pose of another size is left as it is.
  void apply(PoseFrame& pose, const float* positions_mm = nullptr, const std::uint8_t* observed = nullptr) noexcept;

 private:
  fit::RigidPoseFitter fitter_;
  std::optional<fit::KinematicFitter> refiner_;  // with an actor: its body
  detail::PoseWriter writer_;  // the fitted y back into the pose, as the network solvers write theirs
  std::vector<float> y_;       // joints * 9, the window Y layout
};

}  // namespace usolver
