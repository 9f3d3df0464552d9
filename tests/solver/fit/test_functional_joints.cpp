#include <gtest/gtest.h>

#include "toy_body.hpp"
#include "usolver/fit/functional_joints.hpp"

using namespace usolver;
using namespace usolver::fit;

TEST(FunctionalJoints, SphereFitsFindTheActorsJointCentresFromItsMotion) {
  const KinematicBody templ = toy::body(), actor = toy::unlike(templ);
  toy::Take t = toy::take_of(actor, 600, 1.0);
  // Every tenth frame loses a marker of the hip's segment, one frame in fifty has one swapped far off.
  for (int f = 0; f < 600; f += 10) t.seen[static_cast<std::size_t>(f) * actor.markers() + 12] = 0;
  for (int f = 5; f < 600; f += 50) t.xyz[3 * (static_cast<std::size_t>(f) * actor.markers() + 17)] += 300;
  const auto found = functional_joints(templ, t.xyz.data(), t.seen.data(), 600);
  ASSERT_EQ(found.size(), 6u);  // every joint but the root: each parent carries four markers
  for (const FunctionalJoint& c : found) {
    EXPECT_EQ(c.method, "sphere");
    EXPECT_EQ(c.pinned_axes, 3) << "joint " << c.joint;  // the motion turns each about two axes
    double worst = 0;
    for (int f = 0; f < 600; ++f) {
      ASSERT_TRUE(c.world_mm[f].allFinite());
      worst = std::max(worst, (c.world_mm[f] - t.poses[f].p_WJ[c.joint]).norm());
    }
    EXPECT_LT(worst, 2.0) << "joint " << c.joint;  // mm, from a template up to 34 mm off
  }
}

TEST(FunctionalJoints, AStillTakePlacesNoJoint) {
  const KinematicBody templ = toy::body();
  const toy::Take t = toy::take_of(templ, 200, 0.0);
  EXPECT_TRUE(functional_joints(templ, t.xyz.data(), t.seen.data(), 200).empty());
}
