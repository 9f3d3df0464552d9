#include <gtest/gtest.h>

#include "usolver/motion/skeleton.hpp"

using namespace usolver::motion;

TEST(Skeleton, ForwardKinematicsOfAKnownArm) {
  // root at the origin, shoulder 100 mm up, elbow 300 mm along +X from the shoulder.
  Skeleton s{{"root", "shoulder", "elbow"}, {-1, 0, 1}, {Vec3::Zero(), Vec3(0, 0, 100), Vec3(300, 0, 0)}};
  EXPECT_EQ(s.find("elbow"), 2);
  EXPECT_EQ(s.find("wrist"), -1);
  EXPECT_THROW(s.at("wrist"), std::out_of_range);
  // Shoulder turned 90 degrees about Z (up): the elbow swings from +X to +Y.
  const Quat local[3] = {Quat::Identity(), Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ())), Quat::Identity()};
  GlobalPose g;
  forward_kinematics(s, Vec3(10, 20, 0), local, g);
  EXPECT_TRUE(g.p_WJ[1].isApprox(Vec3(10, 20, 100)));
  EXPECT_TRUE(g.p_WJ[2].isApprox(Vec3(10, 320, 100), 1e-9));
  EXPECT_TRUE(g.R_WJ[2].isApprox(g.R_WJ[1]));
  EXPECT_TRUE((g.R_WJ[2] * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
}
