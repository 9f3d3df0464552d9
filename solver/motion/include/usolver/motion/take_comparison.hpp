#pragma once
// Compares two takes of the same motion joint by joint (e.g. an AMC and its BVH conversion).
#include <string>
#include <vector>

#include "usolver/motion/motion_clip.hpp"

namespace usolver::motion {

struct JointAgreement {
  std::string joint;               ///< ASF name
  bool same_rest_chain = false;    ///< every rest offset from the root agrees within 0.5 mm
  double position_p50_mm = 0, position_max_mm = 0;  ///< |p_WJ(a) - p_WJ(b)|, same_rest_chain only
  double bone_p50_mm = 0, bone_max_mm = 0;  ///< |(p_J - p_parent)(a) - (...)(b)|: the parent's rotation
  double bone_p99_mm = 0;
};

/// Joint positions of `b` against `a` over frames a[f] <-> b[f + b_frame_shift]; `b_names` gives
/// the name in `a` of each joint of `b` (see asf_bone_names). Joints of `b` absent in `a` are
/// skipped; a bone is compared only where both rest offsets have the same length (within 0.5 mm).
std::vector<JointAgreement> compare_takes(const Take& a, const Take& b, const std::vector<std::string>& b_names,
                                          int b_frame_shift = 0);

}  // namespace usolver::motion
