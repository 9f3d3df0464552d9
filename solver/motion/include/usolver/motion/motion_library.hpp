#pragma once
// Skeletal motion in the solved-skeleton profile, held in memory for window synthesis.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "usolver/motion/data_split.hpp"
#include "usolver/motion/motion_clip.hpp"
#include "usolver/motion/skeleton_profile.hpp"

namespace usolver::motion {

/// A take reduced to the profile's joints: p_child = p_parent + R_parent * offset_mm[child].
struct ProfileTake {
  std::string subject, take;
  Split split = Split::train;
  double rate_hz = 120;
  int first_frame = 1;
  std::vector<int> parents;                ///< the profile's parents (parents before children)
  std::vector<Vec3> offsets_mm;            ///< per profile joint, parent frame (root: 0)
  std::vector<Eigen::Vector3f> root_mm;    ///< p_W_root per frame
  std::vector<Eigen::Quaternionf> R_WJ;    ///< frame * joints + joint, global, rest-aligned

  int frame_count() const { return static_cast<int>(root_mm.size()); }
};

/// The profile's bones of skeleton `s` (which `bound_profile` is bound to): each joint's rest
/// position relative to its profile parent, world axes, mm (root: 0).
std::vector<Vec3> profile_rest_offsets(const Skeleton& s, const SkeletonProfile& bound_profile);

/// Reduces a take to a bound profile. Throws BadInputError when a dropped joint between two kept
/// ones rotates (the reduced offsets would then be wrong).
ProfileTake to_profile_take(const Take& take, const SkeletonProfile& bound_profile);

/// The profile joints' global poses of one frame of a take, with per-joint offset scales
/// (nullptr = 1) and the root position scaled by root_scale.
void profile_pose(const ProfileTake& take, int frame, const double* offset_scale, double root_scale,
                  std::vector<Mat3>& R_WJ, std::vector<Vec3>& p_WJ);

/// Frames [first, first + count) of a take as joint values in the window Y layout
/// (count * joints * 9: 6D of R_WJ, p_WJ in mm), e.g. a real solve as ground truth.
std::vector<float> profile_joint_values(const ProfileTake& take, int first, int count);

struct MotionLibrary {
  SkeletonProfile profile;
  std::vector<ProfileTake> takes;

  /// Loads every manifest take whose subject's split is in `splits`, pairing each AMC with the
  /// ASF the manifest names. `data_dir` is ../shared/data. Throws BadInputError naming the file.
  static MotionLibrary load(const std::string& data_dir, const SkeletonProfile& profile, const DataSplit& split,
                            const std::vector<Split>& splits, int threads = 1);
  /// The reference skeleton's take: CMU subject 01's first, else the first take (a model's
  /// rest_offsets_mm, the template actor's bones).
  const ProfileTake& reference_take() const;
};

}  // namespace usolver::motion
