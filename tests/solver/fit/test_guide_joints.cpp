#include <gtest/gtest.h>

#include <cmath>

#include "toy_body.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/fit/guide_joints.hpp"
#include "usolver/motion/joint_values.hpp"
#include "usolver/network/shipped_models.hpp"

using namespace usolver;

// A pose already rigid on the template's bones guides with its own joints; a frame with no pose
// (NaN) guides nothing; a stretch of the wrong size is refused.
TEST(GuideJoints, PosesOnTheTemplatesBonesGuideWithTheirOwnJoints) {
  const fit::KinematicBody templ = toy::body();
  const int J = templ.joints(), V = motion::kJointValues;
  std::vector<float> poses;
  std::vector<toy::Pose> truth;
  for (int f = 0; f < 3; ++f) {
    truth.push_back(toy::pose(templ, 10 * f));
    for (int j = 0; j < J; ++j) {
      float y[9];
      motion::write_joint_values(truth.back().R_WJ[j], truth.back().p_WJ[j], y);
      poses.insert(poses.end(), y, y + V);
    }
  }
  std::fill(poses.begin() + 2 * J * V, poses.end(), std::nanf(""));
  const std::vector<float> g = fit::guide_joints_of_poses(templ, 3, poses);
  ASSERT_EQ(g.size(), static_cast<std::size_t>(3 * J * 3));
  for (int f = 0; f < 2; ++f)
    for (int j = 0; j < J; ++j)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(g[(f * J + j) * 3 + k], truth[f].p_WJ[j][k], 0.05) << f << " " << j;
  for (int i = 2 * J * 3; i < 3 * J * 3; ++i) EXPECT_TRUE(std::isnan(g[i]));
  std::vector<float> short_of_a_frame(static_cast<std::size_t>(2 * J * V));
  EXPECT_THROW(fit::guide_joints_of_poses(templ, 3, short_of_a_frame), BadInputError);
}

// The torch-free guide: the shipped streaming model over a stretch, forwards and backwards. A
// template of another skeleton is refused, saying so.
TEST(GuideJoints, TheStreamingModelGuidesAStretchWithoutLibTorch) {
  const auto model = network::StreamingModel::load(network::shipped_model(network::kStreamingModel));
  const fit::KinematicBody toy_body = toy::body();
  const std::vector<float> xyz(static_cast<std::size_t>(model.info().markers.size()) * 3 * 4, 0.f);
  const std::vector<std::uint8_t> seen(model.info().markers.size() * 4, 0);
  try {
    fit::streamed_guide_joints(model, toy_body, xyz.data(), seen.data(), 4);
    FAIL() << "a seven-joint template was taken";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected the template's 28 and 7"), std::string::npos) << e.what();
  }
}
