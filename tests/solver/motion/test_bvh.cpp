#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/bvh.hpp"
#include "usolver/motion/take_comparison.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::motion;

namespace {

const char* kBvh = R"(HIERARCHY
ROOT Hips
{
  OFFSET 5 6 7
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftHip
  {
    OFFSET 10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -40 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.0083333
1 2 3 0 0 0 0 0 0
1 2 3 90 0 0 0 0 0
)";

}  // namespace

TEST(Bvh, ReadsHierarchyAndChannelsIntoTheWorldFrame) {
  test::ScratchDir dir;
  std::ofstream(dir / "a.bvh") << kBvh;
  const WorldFrame w = asf_to_c3d(1.0);  // Y up -> Z up, inches -> mm
  const Take t = read_bvh(dir / "a.bvh", w);
  ASSERT_EQ(t.skeleton.size(), 2);  // End Sites are not joints
  EXPECT_EQ(t.motion.frame_count(), 2);
  EXPECT_NEAR(t.motion.rate_hz, 120.0, 0.01);
  // Position channels are absolute: the root OFFSET is not added on top.
  GlobalPose g;
  forward_kinematics(t.skeleton, t.motion.root_mm[0], t.motion.frame_local(0, 2), g);
  EXPECT_TRUE(g.p_WJ[0].isApprox(Vec3(3, 1, 2) * 25.4));
  EXPECT_TRUE((g.p_WJ[1] - g.p_WJ[0]).isApprox(Vec3(0, 10, 0) * 25.4));
  // Frame 2: the root turned 90 degrees about BVH Z (C3D X): BVH +X (C3D +Y) goes to BVH +Y (C3D +Z).
  forward_kinematics(t.skeleton, t.motion.root_mm[1], t.motion.frame_local(1, 2), g);
  EXPECT_TRUE((g.p_WJ[1] - g.p_WJ[0]).isApprox(Vec3(0, 0, 10) * 25.4, 1e-9));
  EXPECT_EQ(asf_bone_names(t.skeleton), (std::vector<std::string>{"root", "lfemur"}));
}

TEST(Bvh, BadFilesNameFileLineAndProblem) {
  test::ScratchDir dir;
  std::string bad = kBvh;
  bad.replace(bad.rfind("0 0 0\n"), 6, "0 0\n");
  std::ofstream(dir / "b.bvh") << bad;
  try {
    read_bvh(dir / "b.bvh", WorldFrame{});
    FAIL() << "no error";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.bvh:20: expected 9 channel values, got 8"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "c.bvh") << "HIERARCHY\n";
  EXPECT_THROW(read_bvh(dir / "c.bvh", WorldFrame{}), BadInputError);
}

// The cgspeed BVH conversions in motion/bvh against their AMC twins: every joint whose rest chain
// the BVH keeps agrees within 0.05 mm on every frame, and every bone's direction (its parent's
// rotation) within 0.01 mm, except the hand bones whose finger dofs the conversion drops.
TEST(Bvh, CgspeedConversionsMatchTheirAmcTwins) {
  USOLVER_REQUIRE_SHARED();
  const auto data = test::shared_dir() / "data/motion";
  const AsfSkeleton asf = read_asf((data / "cmu/131/131.asf").string());
  for (const char* take : {"131_01", "131_02", "131_03"}) {
    SCOPED_TRACE(take);
    const Take amc = read_amc(asf, (data / "cmu/131" / (std::string(take) + ".amc")).string());
    const Take bvh = read_bvh((data / "bvh" / (std::string(take) + ".bvh")).string(), asf_to_c3d(asf.length_unit));
    int compared = 0;
    for (const auto& g : compare_takes(amc, bvh, asf_bone_names(bvh.skeleton))) {
      SCOPED_TRACE(g.joint);
      if (g.same_rest_chain) {
        EXPECT_LT(g.position_max_mm, 0.05);
        ++compared;
      }
      if (g.joint != "lfingers" && g.joint != "rfingers") {
        EXPECT_LT(g.bone_max_mm, 0.01);
      }
    }
    EXPECT_GE(compared, 14);  // legs, pelvis and spine up to the thorax
  }
}
