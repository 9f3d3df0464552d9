#include <gtest/gtest.h>

#include "toy_body.hpp"
#include "usolver/fit/functional_joints.hpp"

using namespace usolver;
using namespace usolver::fit;

namespace {

// An actor unlike the template: bones 8 % longer, markers moved by up to 25 mm.
KinematicBody actor_of(const KinematicBody& templ) {
  KinematicBody a = templ;
  for (int j = 1; j < a.joints(); ++j) a.bone_mm[j] *= 1.08;
  for (int m = 0; m < a.markers(); ++m) a.marker_mm[m] += Vec3(std::sin(1.7 * m), std::cos(2.3 * m), std::sin(0.9 * m + 1)) * 14.0;
  return a;
}

struct Take {
  std::vector<float> xyz;
  std::vector<std::uint8_t> seen;
  std::vector<toy::Pose> poses;
};

Take take_of(const KinematicBody& actor, int frames, double motion) {
  Take t;
  for (int f = 0; f < frames; ++f) {
    t.poses.push_back(toy::pose(actor, static_cast<int>(f * motion)));
    const auto x = toy::markers(actor, t.poses.back());
    t.xyz.insert(t.xyz.end(), x.begin(), x.end());
  }
  t.seen.assign(static_cast<std::size_t>(frames) * actor.markers(), 1);
  return t;
}

}  // namespace

TEST(FunctionalJoints, SphereFitsFindTheActorsJointCentresFromItsMotion) {
  const KinematicBody templ = toy::body(), actor = actor_of(templ);
  Take t = take_of(actor, 600, 1.0);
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
  const Take t = take_of(templ, 200, 0.0);
  EXPECT_TRUE(functional_joints(templ, t.xyz.data(), t.seen.data(), 200).empty());
}
