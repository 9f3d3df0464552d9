#include "usolver/report/html_report.hpp"

#include <gtest/gtest.h>

#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::report;

namespace {

// Two joints, a root 1 m up and a child 300 mm above it, walking along +X; truth 10 mm higher.
SolvedTake two_joint_take(bool with_truth) {
  SolvedTake s;
  s.title = "walk <test>";
  s.rate_hz = 120;
  s.first_frame = 40;
  s.frames = 10;
  s.joint_names = {"root", "head"};
  s.parents = {-1, 0};
  s.markers = 1;
  for (int t = 0; t < s.frames; ++t) {
    for (int j = 0; j < 2; ++j) {
      const float identity_6d[6] = {1, 0, 0, 0, 1, 0};
      s.solved.insert(s.solved.end(), identity_6d, identity_6d + 6);
      s.solved.insert(s.solved.end(), {10.f * static_cast<float>(t), 0.f, 1000.f + 300.f * static_cast<float>(j)});
      if (with_truth) {
        s.truth.insert(s.truth.end(), identity_6d, identity_6d + 6);
        s.truth.insert(s.truth.end(), {10.f * static_cast<float>(t), 0.f, 1010.f + 300.f * static_cast<float>(j)});
      }
    }
    s.marker_positions_mm.insert(s.marker_positions_mm.end(), {10.f * static_cast<float>(t), 50.f, 1300.f});
    s.marker_observed.push_back(t % 2);
  }
  if (with_truth) s.metrics = {{"MPJPE", {10.0, "mm"}}};
  return s;
}

}  // namespace

TEST(HtmlReport, APageWithFiguresTrajectoriesErrorsAndNothingFetched) {
  const auto html = render_html_report(two_joint_take(true), {{0, 9}, 1});
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("walk &lt;test&gt;"), std::string::npos);  // escaped
  EXPECT_NE(html.find("frame 40"), std::string::npos);
  EXPECT_NE(html.find("frame 49"), std::string::npos);
  EXPECT_NE(html.find("Trajectory of head"), std::string::npos);
  EXPECT_NE(html.find("10.0 mm, 0.0&#176;"), std::string::npos);  // per-joint error of the 10 mm offset
  EXPECT_NE(html.find("<td>MPJPE</td><td>10.00</td>"), std::string::npos);
  std::size_t svgs = 0;
  for (auto at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, 2u * 2 + 3 + 1);  // 2 frames x 2 views, x/y/z trajectories, error bars
  EXPECT_EQ(html.find("http"), std::string::npos);  // self-contained
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("nan"), std::string::npos);
}

TEST(HtmlReport, WithoutTruthItSaysSoAndDrawsNoErrors) {
  const auto html = render_html_report(two_joint_take(false), {});
  EXPECT_NE(html.find("No ground truth was given"), std::string::npos);
  EXPECT_EQ(html.find("Error per joint"), std::string::npos);
  EXPECT_NE(html.find("frame 48"), std::string::npos);  // default figures: 4 spread over the take
}

TEST(HtmlReport, InconsistentInputIsRefusedWithTheReason) {
  auto s = two_joint_take(true);
  s.truth.pop_back();
  EXPECT_THROW(render_html_report(s, {}), BadInputError);
  s = two_joint_take(true);
  try {
    render_html_report(s, {{12}, 0});
    FAIL() << "expected BadInputError";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame index 12"), std::string::npos);
  }
}
