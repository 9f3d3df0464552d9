// Issue 28, item 4 (one rigid skeleton out): a network's joints are free points whose bone
// lengths change from frame to frame; what is published must be forward kinematics of the
// published rotations on the subject's bones.
#include "usolver/fit/rigid_pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "malloc_counter.hpp"
#include "toy_body.hpp"
#include "usolver/motion/joint_values.hpp"
#include "usolver/motion/rotation.hpp"

namespace {

using namespace usolver;
using namespace usolver::fit;
using motion::kJointValues;

// The toy body's pose t as a solver's output y (joints * 9).
std::vector<float> frame_of(const KinematicBody& body, int t) {
  const toy::Pose p = toy::pose(body, t);
  std::vector<float> y(static_cast<std::size_t>(body.joints()) * kJointValues);
  for (int j = 0; j < body.joints(); ++j) motion::write_joint_values(p.R_WJ[j], p.p_WJ[j], &y[j * kJointValues]);
  return y;
}

// What a network gives: each joint moved by up to `mm` (so bones stretch), each rotation turned
// by a few degrees.
std::vector<float> jittered(std::vector<float> y, int t, double mm) {
  for (std::size_t j = 0; j < y.size() / kJointValues; ++j) {
    float* v = &y[j * kJointValues];
    const Vec3 turn = Vec3(std::sin(3.1 * j + t), std::cos(1.3 * j + 2 * t), std::sin(0.7 * j + t)) * 0.05;
    const Vec3 p = motion::joint_position_mm(v) + Vec3(std::sin(1.7 * j + t), std::cos(2.9 * j + t), std::sin(1.1 * j - t)) * mm;
    motion::write_joint_values(motion::axis_angle_to_matrix(turn) * motion::joint_rotation(v), p, v);
  }
  return y;
}

Vec3 position(const std::vector<float>& y, int j) { return motion::joint_position_mm(&y[j * kJointValues]); }

double mean_joint_error(const std::vector<float>& a, const std::vector<float>& b) {
  double sum = 0;
  const int J = static_cast<int>(a.size() / kJointValues);
  for (int j = 0; j < J; ++j) sum += (position(a, j) - position(b, j)).norm();
  return sum / J;
}

}  // namespace

TEST(RigidPoseFitter, MakesFreeJointsForwardKinematicsOfTheirRotationsOnTheBones) {
  const KinematicBody body = toy::body();
  RigidPoseFitter fitter(body.parents, body.bone_mm);
  double before = 0, after = 0;
  for (int t = 0; t < 40; ++t) {
    const std::vector<float> truth = frame_of(body, t);
    std::vector<float> y = jittered(truth, t, 20);
    before += mean_joint_error(y, truth);
    ASSERT_TRUE(fitter.fit(y.data()));
    after += mean_joint_error(y, truth);
    for (int j = 1; j < body.joints(); ++j) {
      const int P = body.parents[j];
      const Vec3 local = motion::joint_rotation(&y[P * kJointValues]).transpose() * (position(y, j) - position(y, P));
      EXPECT_LT((local - body.bone_mm[j]).norm(), 0.01) << "frame " << t << " joint " << j;
    }
  }
  EXPECT_LT(after, before) << "fitting the bones to the joints lands nearer the truth than the free joints";
}

TEST(RigidPoseFitter, LeavesARigidPoseWhereItIs) {
  const KinematicBody body = toy::body();
  RigidPoseFitter fitter(body.parents, body.bone_mm);
  for (int t = 0; t < 10; ++t) {
    const std::vector<float> truth = frame_of(body, 7 * t);
    std::vector<float> y = truth;
    ASSERT_TRUE(fitter.fit(y.data()));
    EXPECT_LT(mean_joint_error(y, truth), 0.01);
    for (int j = 0; j < body.joints(); ++j)
      EXPECT_LT(motion::geodesic_angle(motion::joint_rotation(&y[j * kJointValues]), motion::joint_rotation(&truth[j * kJointValues])), 1e-4);
  }
}

TEST(RigidPoseFitter, LeavesNonFiniteJointsOutAndAFrameWithoutEnoughAsItIs) {
  const KinematicBody body = toy::body();
  RigidPoseFitter fitter(body.parents, body.bone_mm);
  const std::vector<float> truth = frame_of(body, 5);
  std::vector<float> y = truth;
  y[3 * kJointValues + 6] = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(fitter.fit(y.data()));
  for (float v : y) EXPECT_TRUE(std::isfinite(v));
  EXPECT_LT((position(y, 3) - position(truth, 3)).norm(), 0.5) << "the joint follows from the others and its bone";
  std::vector<float> blind(y.size(), std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(fitter.fit(blind.data()));
}

TEST(RigidPoseFitter, AFrameAllocatesNothing) {
  const KinematicBody body = toy::body();
  RigidPoseFitter fitter(body.parents, body.bone_mm);
  std::vector<std::vector<float>> frames;
  for (int t = 0; t < 20; ++t) frames.push_back(jittered(frame_of(body, t), t, 15));
  fitter.fit(frames[0].data());
  const long before = g_mallocs.load();
  for (int t = 1; t < 20; ++t) fitter.fit(frames[t].data());
  EXPECT_EQ(g_mallocs.load() - before, 0);
}

TEST(BoneLengthSd, IsZeroForARigidTakeAndTheSpreadOfAFreeOne) {
  const KinematicBody body = toy::body();
  std::vector<float> rigid, free;
  const int frames = 30;
  for (int t = 0; t < frames; ++t) {
    const auto y = frame_of(body, t);
    rigid.insert(rigid.end(), y.begin(), y.end());
    const auto n = jittered(y, t, 10);
    free.insert(free.end(), n.begin(), n.end());
  }
  double mean = -1;
  EXPECT_LT(bone_length_sd_mm(rigid.data(), frames, body.parents, &mean), 1e-3);
  EXPECT_LT(mean, 1e-3);
  EXPECT_GT(bone_length_sd_mm(free.data(), frames, body.parents, &mean), 3.0);
  EXPECT_GT(mean, 1.0);
  rigid_take(body.parents, body.bone_mm, frames, free.data());
  EXPECT_LT(bone_length_sd_mm(free.data(), frames, body.parents), 0.01);
}
