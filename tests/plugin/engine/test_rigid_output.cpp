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
