#include "usolver/fit/kinematic_fit.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "toy_body.hpp"
#include "usolver/motion/joint_values.hpp"
#include "malloc_counter.hpp"
#include "usolver/core/errors.hpp"

namespace {

using namespace usolver;
using namespace usolver::fit;

// Largest joint position error (mm) and rotation error (deg) of a fitted frame against the truth.
std::pair<double, double> worst_error(const std::vector<float>& y, const toy::Pose& truth) {
  double dp = 0, dr = 0;
  for (std::size_t j = 0; j < truth.p_WJ.size(); ++j) {
    const float* v = &y[j * motion::kJointValues];
    dp = std::max(dp, (motion::joint_position_mm(v) - truth.p_WJ[j]).norm());
    dr = std::max(dr, motion::geodesic_angle(motion::joint_rotation(v), truth.R_WJ[j]) * 180 / M_PI);
  }
  return {dp, dr};
}

TEST(KinematicFitter, RecoversAnExactBodysPoseFromAColdStartAndTracksIt) {
  const KinematicBody body = toy::body();
  KinematicFitter fitter(body);
  std::vector<float> y(body.joints() * motion::kJointValues);
  const std::vector<std::uint8_t> seen(body.markers(), 1);
  for (int t = 0; t < 60; ++t) {
    const toy::Pose truth = toy::pose(body, t);
    ASSERT_TRUE(fitter.fit(toy::markers(body, truth).data(), seen.data(), y.data()));
    const auto [dp, dr] = worst_error(y, truth);
    EXPECT_LT(dp, 0.5) << "frame " << t;
    EXPECT_LT(dr, 0.5) << "frame " << t;
  }
  EXPECT_LT(fitter.last_rms_mm(), 0.1);
}

TEST(KinematicFitter, ShrugsOffShiftedMarkersAndLeavesOutMissingOnes) {
  const KinematicBody body = toy::body();
  KinematicFitter fitter(body);
  std::vector<float> y(body.joints() * motion::kJointValues);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int t = 0; t < 60; ++t) {
    const toy::Pose truth = toy::pose(body, t);
    std::vector<float> x = toy::markers(body, truth);
    std::vector<std::uint8_t> seen(body.markers(), 1);
    // Per joint, maybe one marker shifted by up to 30 cm (Holden's noise) and another occluded,
    // so two of its four stay good.
    for (int j = 0; j < body.joints(); ++j) {
      const int m = 4 * j + (t + j) % 4, other = 4 * j + (t + j + 1) % 4;
      if (u(rng) < 0.4)
        for (int k = 0; k < 3; ++k) x[3 * m + k] += static_cast<float>(300 * (2 * u(rng) - 1));
      if (u(rng) < 0.3) seen[other] = 0, x[3 * other] = 0;  // occluded: the position is meaningless
    }
    x[3 * 4 + 1] = std::numeric_limits<float>::quiet_NaN();  // a NaN counts as unobserved
    fitter.fit(x.data(), seen.data(), y.data());
    if (t < 3) continue;  // from the rest pose the first frames may still settle
    const auto [dp, dr] = worst_error(y, truth);
    EXPECT_LT(dp, 5.0) << "frame " << t;
    EXPECT_LT(dr, 3.0) << "frame " << t;
  }
}

TEST(KinematicFitter, AJointWithNoMarkerSeenHoldsItsLastRotation) {
  const KinematicBody body = toy::body();
  KinematicFitter fitter(body);
  std::vector<float> y(body.joints() * motion::kJointValues);
  std::vector<std::uint8_t> seen(body.markers(), 1);
  const toy::Pose first = toy::pose(body, 0);
  fitter.fit(toy::markers(body, first).data(), seen.data(), y.data());
  const Mat3 local_before = fitter.rotations()[5].transpose() * fitter.rotations()[6];
  for (int m = 24; m < 28; ++m) seen[m] = 0;  // the elbow's four markers
  const toy::Pose next = toy::pose(body, 5);
  fitter.fit(toy::markers(body, next).data(), seen.data(), y.data());
  // Its parent moved and carried it; its own local rotation stayed.
  const Mat3 local_after = fitter.rotations()[5].transpose() * fitter.rotations()[6];
  EXPECT_LT(motion::geodesic_angle(local_before, local_after), 1e-3);
  EXPECT_LT((fitter.positions()[5] - next.p_WJ[5]).norm(), 0.5);
}

TEST(KinematicFitter, TooFewMarkersKeepThePreviousPoseAndSaySo) {
  const KinematicBody body = toy::body();
  KinematicFitter fitter(body);
  std::vector<float> y(body.joints() * motion::kJointValues);
  std::vector<std::uint8_t> seen(body.markers(), 1);
  ASSERT_TRUE(fitter.fit(toy::markers(body, toy::pose(body, 0)).data(), seen.data(), y.data()));
  const std::vector<float> before = y;
  std::fill(seen.begin() + 3, seen.end(), 0);  // three markers left
  EXPECT_FALSE(fitter.fit(toy::markers(body, toy::pose(body, 9)).data(), seen.data(), y.data()));
  EXPECT_EQ(y, before);
}

// Another solver's pose off by a few degrees everywhere (a network's): refined, it meets the
// markers, and a joint whose markers are all hidden keeps the rotation it was given.
TEST(KinematicFitter, RefineMovesAGivenPoseOntoTheMarkersAndKeepsWhatTheyDoNotShow) {
  const KinematicBody body = toy::body();
  KinematicFitter fitter(body);
  const toy::Pose truth = toy::pose(body, 7);
  const std::vector<float> x = toy::markers(body, truth);
  std::vector<std::uint8_t> seen(body.markers(), 1);
  for (int m = 24; m < 28; ++m) seen[m] = 0;  // the elbow's four markers
  std::vector<float> given(body.joints() * motion::kJointValues);
  const Mat3 off = Eigen::AngleAxisd(0.08, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (int j = 0; j < body.joints(); ++j) motion::write_joint_values(off * truth.R_WJ[j], truth.p_WJ[j] + Vec3(15, -10, 5), &given[j * motion::kJointValues]);
  std::vector<float> y = given;
  ASSERT_TRUE(fitter.refine(x.data(), seen.data(), y.data()));
  const auto [dp_given, dr_given] = worst_error(given, truth);
  const auto [dp, dr] = worst_error(y, truth);
  EXPECT_GT(dp_given, 15.0);
  EXPECT_GT(dr_given, 4.0);
  EXPECT_LT(dp, 2.0);
  EXPECT_LT(dr, 1.0);
  // The hidden elbow's local rotation is the given one.
  const Mat3 given_local = motion::joint_rotation(&given[5 * 9]).transpose() * motion::joint_rotation(&given[6 * 9]);
  const Mat3 refined_local = motion::joint_rotation(&y[5 * 9]).transpose() * motion::joint_rotation(&y[6 * 9]);
  EXPECT_LT(motion::geodesic_angle(given_local, refined_local) * 180 / M_PI, 1.0);
  std::fill(seen.begin() + 3, seen.end(), 0);  // three markers left: nothing to refine with
  std::vector<float> untouched = given;
  EXPECT_FALSE(fitter.refine(x.data(), seen.data(), untouched.data()));
  EXPECT_EQ(untouched, given);
}

TEST(KinematicFitter, AFrameAllocatesNothing) {
  const KinematicBody body = toy::body();
  KinematicFitter fitter(body);
  std::vector<float> y(body.joints() * motion::kJointValues);
  std::vector<std::uint8_t> seen(body.markers(), 1);
  std::vector<std::vector<float>> frames;
  for (int t = 0; t < 20; ++t) frames.push_back(toy::markers(body, toy::pose(body, t)));
  fitter.fit(frames[0].data(), seen.data(), y.data());  // the start from the rest pose
  seen[5] = 0;
  const long before = g_mallocs.load();
  for (int t = 1; t < 20; ++t) fitter.fit(frames[t].data(), seen.data(), y.data());
  EXPECT_EQ(g_mallocs.load() - before, 0);
  EXPECT_GT(g_mallocs.load(), 0) << "the counter sees allocations at all";
}

TEST(KinematicFitter, RefusesABodyWhoseMarkersRideNoJoint) {
  KinematicBody body = toy::body();
  body.marker_joint[2] = 9;
  EXPECT_THROW(KinematicFitter{body}, BadInputError);
}

TEST(FitTake, CalibratesAScaledSubjectAndSolvesTheTakeFrameByFrame) {
  const KinematicBody truth_body = [] {
    KinematicBody b = toy::body();
    for (auto& bone : b.bone_mm) bone *= 1.08;                                 // a taller subject
    for (std::size_t m = 0; m < b.marker_mm.size(); ++m) b.marker_mm[m] += Vec3(12, -8, 10) * ((m % 4) - 1.5);  // placed differently
    return b;
  }();
  const int frames = 240;
  std::vector<float> x;
  std::vector<toy::Pose> truth;
  for (int t = 0; t < frames; ++t) {
    truth.push_back(toy::pose(truth_body, t));
    const auto m = toy::markers(truth_body, truth.back());
    x.insert(x.end(), m.begin(), m.end());
  }
  const std::vector<std::uint8_t> seen(static_cast<std::size_t>(frames) * truth_body.markers(), 1);
  const KinematicBody templ = toy::body();
  // Mean joint position error over the take (mm).
  auto mean_error = [&](const std::vector<float>& y) {
    double sum = 0;
    for (int t = 0; t < frames; ++t)
      for (int j = 0; j < templ.joints(); ++j)
        sum += (motion::joint_position_mm(&y[(t * templ.joints() + j) * motion::kJointValues]) - truth[t].p_WJ[j]).norm();
    return sum / (frames * templ.joints());
  };
  const double calibrated = mean_error(fit_take(templ, x.data(), seen.data(), frames, 120.0, 2.0));
  const double uncalibrated = mean_error(fit_take(templ, x.data(), seen.data(), frames, 120.0, 0.0));
  EXPECT_LT(calibrated, 2.0);
  EXPECT_GT(uncalibrated, 5 * calibrated);
}

}  // namespace
