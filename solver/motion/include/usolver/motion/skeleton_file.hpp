#pragma once
// An actor's skeleton from a stage's own calibration, for a calibration of the markers alone.
#include <string>
#include <vector>

#include "usolver/motion/skeleton.hpp"
#include "usolver/motion/skeleton_profile.hpp"

namespace usolver::motion {

/// The skeleton of `path` in the world frame (C3D axes, mm): an ASF (a Vicon skeleton export,
/// in its own :units), or a BVH of the profile's skeleton as usolver-solve writes one (ASF axes,
/// Y up, cm). Throws BadInputError naming the file and what is wrong.
Skeleton read_skeleton_file(const std::string& path);

/// The profile's bones (profile_rest_offsets) of the skeleton in `path`; throws BadInputError
/// naming the file when it lacks one of the profile's joints.
std::vector<Vec3> profile_bones_of_file(const std::string& path, SkeletonProfile profile);

}  // namespace usolver::motion
