#pragma once
// Biovision hierarchy (BVH) files: hierarchy with offsets, then one line of channels per frame.
#include <string>

#include "usolver/motion/motion_clip.hpp"
#include "usolver/motion/world_frame.hpp"

namespace usolver::motion {

/// Reads a BVH into the world frame `frame` (End Sites are not joints). When the root has
/// position channels they are its absolute position and its OFFSET is ignored (as cgspeed's CMU
/// conversions write it: OFFSET = the first frame's position). Throws BadInputError naming file, line and problem.
Take read_bvh(const std::string& path, const WorldFrame& frame);

}  // namespace usolver::motion

namespace usolver::motion {

/// The ASF bone name of every joint of a CMU BVH conversion. Two naming families exist and use
/// some names for different bones: cgspeed's (LeftCollar, LeftShoulder = lhumerus, Chest2, Neck =
/// upperneck) and MotionBuilder's (LeftShoulder = lclavicle, LeftArm, Spine1, Neck = lowerneck);
/// the family is told by its distinctive names. Names already ASF pass through unchanged.
std::vector<std::string> asf_bone_names(const Skeleton& bvh);

}  // namespace usolver::motion
