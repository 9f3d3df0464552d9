#include <gtest/gtest.h>

#include "test_paths.hpp"
#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/motion_library.hpp"

using namespace usolver;
using namespace usolver::motion;

// The reduced skeleton's FK gives exactly the full skeleton's joint poses for the kept joints.
TEST(MotionLibrary, ReducedTakesReproduceTheFullSkeleton) {
  USOLVER_REQUIRE_SHARED();
  const auto data = test::shared_dir() / "data/motion";
  const Take take = read_amc(read_asf((data / "hdm05/HDM_mm.asf").string()),
                             (data / "hdm05/mm/HDM_mm_depositFloorR_019_120.amc").string());
  SkeletonProfile profile = load_skeleton_profile(default_skeleton_profile_path());
  profile.bind(take.skeleton);
  const ProfileTake reduced = to_profile_take(take, profile);
  ASSERT_EQ(reduced.frame_count(), take.motion.frame_count());
  GlobalPose full;
  std::vector<Mat3> R;
  std::vector<Vec3> p;
  for (int f = 0; f < reduced.frame_count(); f += 37) {
    forward_kinematics(take.skeleton, take.motion.root_mm[f], take.motion.frame_local(f, take.skeleton.size()), full);
    profile_pose(reduced, f, nullptr, 1.0, R, p);
    for (int k = 0; k < profile.size(); ++k) {
      EXPECT_LT((p[k] - full.p_WJ[profile.source[k]]).norm(), 0.01) << profile.joints[k];
      EXPECT_LT(geodesic_angle(R[k], full.R_WJ[profile.source[k]]), 1e-6) << profile.joints[k];
    }
  }
}

TEST(MotionLibrary, LoadsASplitFromTheManifest) {
  USOLVER_REQUIRE_SHARED();
  const auto lib = MotionLibrary::load((test::shared_dir() / "data").string(),
                                       load_skeleton_profile(default_skeleton_profile_path()),
                                       load_data_split(default_data_split_path()), {Split::validation}, 2);
  ASSERT_EQ(lib.takes.size(), 15u);
  EXPECT_EQ(lib.profile.parents.size(), 23u);
  for (const auto& t : lib.takes) {
    EXPECT_EQ(t.split, Split::validation);
    EXPECT_TRUE(t.subject == "07" || t.subject == "49") << t.subject;
    EXPECT_GT(t.frame_count(), 0);
  }
}
