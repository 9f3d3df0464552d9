#pragma once
// A joint hierarchy with rest offsets, and forward kinematics over it.
//
// Rotations are "rest-aligned": every joint frame coincides with the world axes in the rest pose
// (the ASF zero pose / BVH offsets pose), so a joint's global rotation R_WJ is the identity at
// rest whatever a subject's ASF bone axes are. Positions are in millimetres in the world frame
// of the capture (C3D of CMU data: Z up).
#include <string>
#include <vector>

#include "usolver/motion/rotation.hpp"

namespace usolver::motion {

struct Skeleton {
  std::vector<std::string> names;  ///< joint i is named after the bone that rotates about it
  std::vector<int> parents;        ///< parents[i] < i; -1 for the root (joint 0)
  std::vector<Vec3> offsets_mm;    ///< joint i's rest position relative to its parent, world axes

  int size() const { return static_cast<int>(names.size()); }
  /// Index of a joint by name, or -1.
  int find(const std::string& name) const;
  /// Index of a joint by name; throws std::out_of_range naming the joint when absent.
  int at(const std::string& name) const;
};

/// Global transforms of every joint for one frame.
struct GlobalPose {
  std::vector<Mat3> R_WJ;  ///< rotation of joint J in world (rest-aligned)
  std::vector<Vec3> p_WJ;  ///< position of joint J in world, mm
};

/// FK: R_WJ = R_WP * local[J], p_WJ = p_WP + R_WP * offset[J]; the root's position is p_W_root.
/// `local` holds one rotation per joint (root: its global rotation). `out` is resized once.
void forward_kinematics(const Skeleton& skeleton, const Vec3& p_W_root_mm, const Quat* local,
                        GlobalPose& out);

}  // namespace usolver::motion
