#include "usolver/wire/output_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "usolver/core/errors.hpp"

using namespace usolver;

namespace {

constexpr float h = 0.70710678f;  // cos 45° = sin 45°

Quatf multiply(Quatf a, Quatf b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// q v q*: the quaternion rotation every engine uses, whatever its handedness.
Vec3f rotate(Quatf q, Vec3f v) {
  const auto r = multiply(multiply(q, {0.f, v.x, v.y, v.z}), {q.w, -q.x, -q.y, -q.z});
  return {r.x, r.y, r.z};
}

void expect_near(Vec3f a, Vec3f b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// Two-joint chain: root at (1000, 2000, 900) mm turned 90° about up, child 300 mm forward.
SkeletonDefinition chain() {
  SkeletonDefinition d;
  d.joint_names = {"root", "child"};
  d.parents = {-1, 0};
  d.rest_offsets = {{0.f, 0.f, 0.f}, {300.f, 0.f, 0.f}};
  return d;
}

PoseFrame chain_pose() {
  PoseFrame p;
  const Quatf turn{h, 0.f, 0.f, h};  // +90° about +Z_W (up): forward (+X) turns to left (+Y)
  const Vec3f root{1000.f, 2000.f, 900.f};
  p.joints.resize(2);
  p.joints[0] = {turn, root, turn, root};
  const Vec3f offset{300.f, 0.f, 0.f};
  const auto r = rotate(turn, offset);
  p.joints[1] = {Quatf{}, offset, turn, {root.x + r.x, root.y + r.y, root.z + r.z}};
  p.confidence = {0.25f, 0.75f};
  return p;
}

}  // namespace

TEST(OutputProfile, NamesRoundTripAndUnknownNamesAreRefused) {
  for (auto p : {OutputProfile::raw, OutputProfile::unreal, OutputProfile::unity})
    EXPECT_EQ(parse_output_profile(to_string(p)), p);
  EXPECT_FALSE(parse_output_profile("blender"));
}

TEST(OutputProfile, RawIsTheCaptureFrameUnchanged) {
  const auto& a = axes_of(OutputProfile::raw);
  expect_near(to_profile(a, Vec3f{1.f, 2.f, 3.f}), {1.f, 2.f, 3.f});
  const auto q = to_profile(a, Quatf{h, 0.f, 0.f, h});
  EXPECT_FLOAT_EQ(q.z, h);
}

TEST(OutputProfile, ABoneAlongForwardStaysForwardInEachProfile) {
  const Vec3f forward_300mm{300.f, 0.f, 0.f};
  expect_near(to_profile(axes_of(OutputProfile::unreal), forward_300mm), {30.f, 0.f, 0.f});   // +X, cm
  expect_near(to_profile(axes_of(OutputProfile::unity), forward_300mm), {0.f, 0.f, 0.3f});    // +Z, m
  const Vec3f left_1m{0.f, 1000.f, 0.f}, up_1m{0.f, 0.f, 1000.f};
  expect_near(to_profile(axes_of(OutputProfile::unreal), left_1m), {0.f, -100.f, 0.f});  // Y is right
  expect_near(to_profile(axes_of(OutputProfile::unity), left_1m), {-1.f, 0.f, 0.f});     // X is right
  expect_near(to_profile(axes_of(OutputProfile::unreal), up_1m), {0.f, 0.f, 100.f});
  expect_near(to_profile(axes_of(OutputProfile::unity), up_1m), {0.f, 1.f, 0.f});
}

TEST(OutputProfile, AQuarterTurnAboutUpTurnsForwardToLeftInEachProfile) {
  const Quatf turn{h, 0.f, 0.f, h};
  const auto ue = to_profile(axes_of(OutputProfile::unreal), turn);
  EXPECT_NEAR(ue.w, h, 1e-6f);
  EXPECT_NEAR(ue.z, -h, 1e-6f);  // left-handed: the same turn is -90° about Z
  expect_near(rotate(ue, {1.f, 0.f, 0.f}), {0.f, -1.f, 0.f});  // forward -> left (-Y)
  const auto unity = to_profile(axes_of(OutputProfile::unity), turn);
  EXPECT_NEAR(unity.w, h, 1e-6f);
  EXPECT_NEAR(unity.y, -h, 1e-6f);
  expect_near(rotate(unity, {0.f, 0.f, 1.f}), {-1.f, 0.f, 0.f});  // forward -> left (-X)
}

TEST(OutputProfile, ConversionCommutesWithRotatingAnyVector) {
  const Quatf q{0.5f, 0.5f, -0.5f, 0.5f};
  const Vec3f v{120.f, -40.f, 75.f};
  for (auto p : {OutputProfile::unreal, OutputProfile::unity}) {
    const auto& a = axes_of(p);
    const auto expected = to_profile(a, rotate(q, v));
    expect_near(rotate(to_profile(a, q), to_profile(a, v)), expected, 1e-4f);
  }
}

TEST(OutputProfile, PosesKeepLocalAndGlobalConsistentAndSkeletonsAreStamped) {
  for (auto p : {OutputProfile::raw, OutputProfile::unreal, OutputProfile::unity}) {
    ProfileConverter c(p, chain());
    const auto& s = c.skeleton();
    EXPECT_EQ(s.profile, to_string(p));
    EXPECT_EQ(s.length_unit, axes_of(p).length_unit);
    EXPECT_EQ(s.up_axis, axes_of(p).up_axis);
    EXPECT_EQ(s.handedness, axes_of(p).handedness);
    auto pose = chain_pose();
    c.convert(pose);
    const auto& root = pose.joints[0];
    const auto& child = pose.joints[1];
    // child global = root global ∘ child local, in the profile's frame too.
    const auto r = rotate(root.global_rotation, child.local_translation);
    expect_near(child.global_translation, {root.global_translation.x + r.x, root.global_translation.y + r.y,
                                              root.global_translation.z + r.z}, 1e-3f);
    expect_near(s.rest_offsets[1], to_profile(axes_of(p), Vec3f{300.f, 0.f, 0.f}));
  }
  ProfileConverter unreal(OutputProfile::unreal, chain());
  auto pose = chain_pose();
  unreal.convert(pose);
  // The turned root's child sits 30 cm to the root's left: -Y in Unreal.
  expect_near(pose.joints[1].global_translation, {100.f, -230.f, 90.f}, 1e-3f);
}

TEST(OutputProfile, UnrealOrdersJointsParentFirstWithTheRootAtMinusOne) {
  SkeletonDefinition d;
  d.joint_names = {"hand", "root", "arm", "head"};
  d.parents = {2, -1, 1, 1};
  d.rest_offsets = {{1.f, 0.f, 0.f}, {0.f, 0.f, 0.f}, {2.f, 0.f, 0.f}, {0.f, 0.f, 3.f}};
  ProfileConverter c(OutputProfile::unreal, d);
  const auto& s = c.skeleton();
  EXPECT_EQ(s.joint_names, (std::vector<std::string>{"root", "arm", "hand", "head"}));
  EXPECT_EQ(s.parents, (std::vector<std::int16_t>{-1, 0, 1, 0}));
  PoseFrame pose;
  pose.joints.resize(4);
  for (int j = 0; j < 4; ++j) pose.joints[static_cast<std::size_t>(j)].global_translation = {10.f * static_cast<float>(j), 0.f, 0.f};
  pose.confidence = {0.f, 0.1f, 0.2f, 0.3f};
  c.convert(pose);
  EXPECT_FLOAT_EQ(pose.joints[2].global_translation.x, 0.f);  // "hand" was joint 0
  EXPECT_FLOAT_EQ(pose.joints[1].global_translation.x, 2.f);  // "arm" was joint 2, mm -> cm
  EXPECT_FLOAT_EQ(pose.confidence[0], 0.1f);
  // raw and unity keep the solver's order.
  EXPECT_EQ(ProfileConverter(OutputProfile::unity, d).skeleton().joint_names, d.joint_names);
}

TEST(OutputProfile, ACyclicHierarchyIsRefused) {
  EXPECT_THROW(parent_first_order({1, 0}), BadInputError);
}
