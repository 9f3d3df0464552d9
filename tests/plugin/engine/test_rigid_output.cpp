#include "usolver/plugin/rigid_output.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace usolver;

namespace {

SkeletonDefinition chain() {
  SkeletonDefinition s;
  s.joint_names = {"root", "a", "b", "c"};
  s.parents = {-1, 0, 1, 2};
  s.rest_offsets = {{0, 0, 0}, {0, 0, 300}, {0, 0, 250}, {0, 0, 200}};
  return s;
}

// A straight chain up +Z from (100, 0, 900) mm, every bone `stretch` times its rest length.
PoseFrame stretched(float stretch) {
  PoseFrame p;
  const SkeletonDefinition s = chain();
  float z = 900;
  for (std::size_t j = 0; j < s.parents.size(); ++j) {
    z += s.rest_offsets[j].z * stretch;
    p.joints.push_back({{}, {}, {}, {100, 0, z}});
  }
  p.confidence.assign(4, 0.5f);
  p.quality = 0.5f;
  return p;
}

}  // namespace

TEST(RigidOutput, RewritesEveryJointAsTheBonesForwardKinematicsAndKeepsConfidence) {
  RigidOutput rigid(chain());
  PoseFrame p = stretched(1.1f);
  rigid.apply(p);
  const SkeletonDefinition s = chain();
  for (std::size_t j = 1; j < p.joints.size(); ++j) {
    const auto& t = p.joints[j].local_translation;
    EXPECT_NEAR(std::hypot(t.x - s.rest_offsets[j].x, t.y - s.rest_offsets[j].y, t.z - s.rest_offsets[j].z), 0, 1e-3) << j;
    const float length = p.joints[j].global_translation.z - p.joints[j - 1].global_translation.z;
    EXPECT_NEAR(length, s.rest_offsets[j].z, 0.01) << "a straight chain stays straight, on its own bones";
  }
  // The 10 % too long chain is centred on the targets: the root moves up, the tip down.
  EXPECT_GT(p.joints[0].global_translation.z, 900.f);
  EXPECT_LT(p.joints[3].global_translation.z, stretched(1.1f).joints[3].global_translation.z);
  EXPECT_EQ(p.confidence, std::vector<float>(4, 0.5f));
  EXPECT_FLOAT_EQ(p.quality, 0.5f);
}

TEST(RigidOutput, APoseOfAnotherSkeletonIsLeftAsItIs) {
  RigidOutput rigid(chain());
  PoseFrame p = stretched(1.1f);
  p.joints.pop_back();
  const auto before = p.joints.back().global_translation.z;
  rigid.apply(p);
  EXPECT_FLOAT_EQ(p.joints.back().global_translation.z, before);
}

// With the subject's actor, the pose is refined onto its frame's markers on the actor's body: the
// chain the network placed 40 mm off lands on the markers; with no markers (or too few seen) it
// is only made rigid, where the network put it.
TEST(RigidOutput, WithAnActorThePoseIsRefinedOntoTheFramesMarkers) {
  const SkeletonDefinition s = chain();
  fit::KinematicBody actor;
  actor.parents.assign(s.parents.begin(), s.parents.end());
  for (const auto& b : s.rest_offsets) actor.bone_mm.emplace_back(b.x, b.y, b.z);
  std::vector<float> markers;  // two per joint, 60 mm to each side; the chain stands at x = 100
  for (int j = 0; j < 4; ++j)
    for (const double side : {60.0, -60.0}) {
      actor.marker_joint.push_back(j);
      actor.marker_mm.emplace_back(0, side, 0);
      actor.marker_sigma_mm.push_back(fit::Vec3::Constant(10));
      const PoseFrame truth = stretched(1.0f);
      markers.insert(markers.end(), {truth.joints[j].global_translation.x, static_cast<float>(side), truth.joints[j].global_translation.z});
    }
  const std::vector<std::uint8_t> seen(8, 1), none(8, 0);
  RigidOutput refined(s, actor);
  PoseFrame off = stretched(1.0f);
  for (auto& j : off.joints) j.global_translation.x += 40, j.global_rotation = {1, 0, 0, 0};
  PoseFrame p = off;
  refined.apply(p, markers.data(), seen.data());
  for (std::size_t j = 0; j < p.joints.size(); ++j) EXPECT_NEAR(p.joints[j].global_translation.x, 100.f, 1.0f) << j;
  p = off;
  refined.apply(p, markers.data(), none.data());
  for (std::size_t j = 0; j < p.joints.size(); ++j) EXPECT_NEAR(p.joints[j].global_translation.x, 140.f, 1.0f) << j;
  p = off;
  refined.apply(p);
  EXPECT_NEAR(p.joints[3].global_translation.x, 140.f, 1.0f);
}
