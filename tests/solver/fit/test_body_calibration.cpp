#include <gtest/gtest.h>

#include <algorithm>

#include "toy_body.hpp"
#include "usolver/fit/actor_plausibility.hpp"
#include "usolver/fit/body_calibration.hpp"
#include "usolver/motion/corruption.hpp"

using namespace usolver;
using namespace usolver::fit;

namespace {

using toy::Take;
using toy::take_of;

}  // namespace

TEST(BodyCalibration, RecoversAnActorsBonesAndMarkersFromARangeOfMotion) {
  const KinematicBody templ = toy::body(), actor = toy::unlike(templ);
  const Take t = take_of(actor, 400, 1.0);
  CalibrationOptions options;
  options.residual_mm = 2;
  const BodyCalibration cal = calibrate_body(templ, t.xyz.data(), t.seen.data(), t.frames, {}, options);
  EXPECT_EQ(static_cast<int>(cal.frames.size()), options.max_frames);
  EXPECT_LT(cal.rms_mm, 1.0);
  double bone = 0, marker = 0, before = 0;
  for (int j = 1; j < actor.joints(); ++j) bone = std::max(bone, (cal.body.bone_mm[j] - actor.bone_mm[j]).norm());
  // A segment's rest orientation about its child bone (a twist) is a convention no marker shows:
  // turning its frame and its markers together moves nothing. What the markers do pin is where
  // each sits on its segment: its distance from the joint and from the segment's other markers.
  auto placement_error = [&](const KinematicBody& b, int m) {
    double worst = std::abs(b.marker_mm[m].norm() - actor.marker_mm[m].norm());
    for (int n = 0; n < actor.markers(); ++n)
      if (n != m && actor.marker_joint[n] == actor.marker_joint[m])
        worst = std::max(worst, std::abs((b.marker_mm[m] - b.marker_mm[n]).norm() - (actor.marker_mm[m] - actor.marker_mm[n]).norm()));
    return worst;
  };
  for (int m = 0; m < actor.markers(); ++m) {
    marker = std::max(marker, placement_error(cal.body, m));
    before = std::max(before, placement_error(templ, m));
  }
  EXPECT_LT(bone, 3.0);    // mm: from up to 34 mm off
  EXPECT_LT(marker, 3.0);  // mm
  EXPECT_GT(before, 20.0);
  for (const auto& c : cal.markers) EXPECT_FALSE(c.poorly_constrained);
}

TEST(BodyCalibration, PicksFramesOfDifferentPoses) {
  const KinematicBody templ = toy::body();
  // The motion holds still for 300 frames, then moves for 100: the picks go to the moving part.
  Take still = take_of(templ, 300, 0.0), moving = take_of(templ, 100, 3.0);
  still.xyz.insert(still.xyz.end(), moving.xyz.begin(), moving.xyz.end());
  still.seen.insert(still.seen.end(), moving.seen.begin(), moving.seen.end());
  const BodyCalibration cal = calibrate_body(templ, still.xyz.data(), still.seen.data(), 400);
  int in_still = 0;
  for (int f : cal.frames) in_still += f < 300;
  EXPECT_LE(in_still, 1);
  EXPECT_GE(cal.frames.size(), 30u);
}

TEST(BodyCalibration, ATakeWithTooLittleMotionIsReportedAsPoorlyConstrained) {
  const KinematicBody templ = toy::body(), actor = toy::unlike(templ);
  const Take t = take_of(actor, 200, 0.0);  // one pose, held
  const BodyCalibration cal = calibrate_body(templ, t.xyz.data(), t.seen.data(), t.frames);
  int weak_bones = 0;
  for (const auto& b : cal.bones) weak_bones += b.poorly_constrained;
  EXPECT_GE(weak_bones, 3);
  const Take moving = take_of(actor, 400, 1.0);
  const BodyCalibration good = calibrate_body(templ, moving.xyz.data(), moving.seen.data(), moving.frames);
  int good_weak = 0;
  for (const auto& b : good.bones) good_weak += b.poorly_constrained;
  EXPECT_LT(good_weak, weak_bones);
}

TEST(BodyCalibration, NoUsableFrameLeavesTheTemplate) {
  const KinematicBody templ = toy::body();
  Take t = take_of(templ, 10, 1.0);
  std::fill(t.seen.begin(), t.seen.end(), 0);
  const BodyCalibration cal = calibrate_body(templ, t.xyz.data(), t.seen.data(), t.frames);
  EXPECT_TRUE(cal.frames.empty());
  EXPECT_EQ(cal.body.marker_mm, templ.marker_mm);
}

// The calibration's plausibility gate judged every marker by its plain RMS residual, so the
// paper's noise (up to a fifth of each marker's frames shifted by up to 0.3 m) made a good
// calibration look like garbage (median RMS 133 mm on usolver-eval's synthetic takes) and
// usolver-eval's calibrated protocol stopped. Each marker's median residual is what it judges.
TEST(BodyCalibration, ThePapersNoiseLeavesEachMarkersMedianResidualSmall) {
  const KinematicBody templ = toy::body(), actor = toy::unlike(templ);
  Take t = take_of(actor, 400, 1.0);
  motion::Rng rng(11);
  std::vector<int> neighbour(static_cast<std::size_t>(actor.markers()));
  for (int m = 0; m < actor.markers(); ++m) neighbour[m] = m ^ 1;
  motion::CorruptionConfig paper;  // occlusion and shift 0.1, beta 0.3 m
  paper.sigma_occlusion = paper.sigma_shift = 0.2;  // the worst window the paper draws, every window
  for (int w = 0; w + 32 <= t.frames; w += 32)
    motion::corrupt_markers(paper, rng, 32, actor.markers(), neighbour, &t.xyz[static_cast<std::size_t>(w) * actor.markers() * 3],
                            &t.seen[static_cast<std::size_t>(w) * actor.markers()]);
  const BodyCalibration cal = calibrate_body(templ, t.xyz.data(), t.seen.data(), t.frames, {}, {});
  std::vector<double> medians, rms;
  for (const auto& r : cal.residuals) medians.push_back(r.median_mm), rms.push_back(r.rms_mm);
  std::nth_element(medians.begin(), medians.begin() + medians.size() / 2, medians.end());
  std::nth_element(rms.begin(), rms.begin() + rms.size() / 2, rms.end());
  EXPECT_GT(rms[rms.size() / 2], 50.0) << "the noise no longer shows in the RMS: the test lost its point";
  EXPECT_LT(medians[medians.size() / 2], 10.0);
  const std::vector<std::string> joints{"root", "spine", "chest", "hip", "knee", "shoulder", "elbow"};
  std::vector<double> judged;
  for (const auto& r : cal.residuals) judged.push_back(r.median_mm);
  EXPECT_EQ(implausibility(cal.body, templ, joints, judged, t.xyz.data(), t.seen.data(), cal.frames), "");
}

// Another solver's joints (a network's) guide what the markers leave free: one pose held pins no
// joint centre, yet with the actor's joints given the bones come out right.
TEST(BodyCalibration, GuidesPlaceTheJointsAStillTakeCannot) {
  const KinematicBody templ = toy::body(), actor = toy::unlike(templ);
  const Take t = take_of(actor, 200, 0.0);
  std::vector<float> guides;
  for (const auto& p : t.poses)
    for (const Vec3& q : p.p_WJ) guides.insert(guides.end(), {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())});
  auto worst_bone = [&](const KinematicBody& b) {
    double worst = 0;
    for (int j = 1; j < actor.joints(); ++j) worst = std::max(worst, (b.bone_mm[j] - actor.bone_mm[j]).norm());
    return worst;
  };
  CalibrationOptions options;
  options.residual_mm = 2;
  const double unguided = worst_bone(calibrate_body(templ, t.xyz.data(), t.seen.data(), t.frames, {}, options).body);
  options.guide_joints_mm = guides.data();
  const BodyCalibration guided = calibrate_body(templ, t.xyz.data(), t.seen.data(), t.frames, {}, options);
  EXPECT_LT(worst_bone(guided.body), 3.0);  // mm, from bones up to 34 mm off (one frame: the priors still pull a little)
  EXPECT_GT(unguided, 10.0);
  EXPECT_EQ(guided.body.markers(), templ.markers());  // the guides are not the actor's markers
  EXPECT_EQ(guided.residuals.size(), static_cast<std::size_t>(templ.markers()));
}
