#pragma once
// The actor a take's solve implies: what a stage's own calibration (a Vicon VSK) holds, and the
// reference a calibration from the markers alone is scored against.
#include "usolver/fit/actor.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/marker_trajectories.hpp"
#include "usolver/motion/motion_clip.hpp"
#include "usolver/motion/skeleton_profile.hpp"

namespace usolver::fit {

/// The bones of `solve`'s skeleton reduced to `bound_profile` (bound to it), and each of
/// `layout`'s markers' offsets fitted to the solve in closed form (motion::calibrate_layout);
/// solve frame f pairs with capture frame f + marker_shift. residual_mm per marker, rms_mm over
/// every paired sample (`samples`, when given, gets their count). Throws BadInputError as
/// calibrate_layout does (a marker the capture lacks or sees in fewer than 10 paired frames).
Actor oracle_actor(const motion::Take& solve, const motion::SkeletonProfile& bound_profile, const motion::MarkerTrajectories& capture,
                   int marker_shift, const motion::MarkerLayout& layout, int* samples = nullptr);

/// Rest-pose joint and marker positions of `body` (mm, world axes), both taken relative to the
/// markers' centroid, so that two actors compare as a calibration is judged: bones and markers
/// together, wherever each stands.
struct RestPose {
  std::vector<Vec3> joints, markers;
};
RestPose centred_rest_pose(const KinematicBody& body);

}  // namespace usolver::fit
