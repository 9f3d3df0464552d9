#include <gtest/gtest.h>

#include "test_paths.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/motion/layout_model.hpp"

using namespace usolver;
using namespace usolver::motion;

namespace {

MarkerLayout calibration(const Vec3& lfwt, double residual, const Vec3& head) {
  return {"c", "s", "", {{"LFWT", "root", lfwt, Vec3::Constant(10), "", residual}, {"RFWT", "root", Vec3(100, -120, 0), Vec3::Constant(10), "", residual},
                         {"LFHD", "head", head, Vec3::Constant(10), "", residual}}, {}};
}

}  // namespace

TEST(LayoutModel, MeansWeighByFitAndSpreadsComeFromThePopulationOrTheCalibrations) {
  PopulationSpread pop;
  pop.groups.push_back({"head", {"LFHD"}, true, Vec3(24, 12, 23), Vec3::Constant(0.8), false, true});
  pop.groups.push_back({"waist", {"LFWT", "RFWT"}, false, Vec3::Zero(), Vec3(0.5, 0.7, 0.8), true, true});
  const MarkerLayout model = fit_layout_model(
      {calibration(Vec3(100, 120, 0), 10, Vec3(80, 90, 150)), calibration(Vec3(100, 160, 0), 20, Vec3(80, 90, 150))}, pop, "m");
  EXPECT_EQ(model.name, "m");
  // 1/10^2 against 1/20^2: four to one.
  EXPECT_NEAR(model.markers[0].offset_mm.y(), (4 * 120 + 160) / 5.0, 1e-9);
  EXPECT_EQ(model.markers[0].group, "waist");
  // Unmeasured: pooled with one pseudo-observation of 15 mm.
  const double dy1 = 120 - 128.0, dy2 = 160 - 128.0;
  EXPECT_NEAR(model.markers[0].sigma_mm.y(), std::sqrt((225 + dy1 * dy1 + dy2 * dy2) / 2), 1e-9);
  EXPECT_NEAR(model.markers[0].sigma_mm.x(), std::sqrt(225 / 2.0), 1e-9);
  EXPECT_TRUE(model.markers[2].sigma_mm.isApprox(Vec3(24, 12, 23)));  // measured
  ASSERT_EQ(model.groups.size(), 2u);
  EXPECT_TRUE(model.group("waist")->mirror_y);
}

TEST(LayoutModel, AnUnreliableCalibrationWidensTheSpread) {
  PopulationSpread pop;
  const MarkerLayout model = fit_layout_model({calibration(Vec3(100, 120, 0), 90, Vec3(80, 90, 150))}, pop, "m");
  EXPECT_GE(model.markers[0].sigma_mm.minCoeff(), 90.0);
}

TEST(LayoutModel, MismatchedCalibrationsAreRefused) {
  MarkerLayout other = calibration(Vec3::Zero(), 10, Vec3::Zero());
  other.markers[1].joint = "lfemur";
  EXPECT_THROW(fit_layout_model({calibration(Vec3::Zero(), 10, Vec3::Zero()), other}, {}, "m"), BadInputError);
  EXPECT_THROW(fit_layout_model({}, {}, "m"), BadInputError);
}

TEST(LayoutModel, TheShippedPopulationLoads) {
  const PopulationSpread pop = load_population_spread(default_population_spread_path());
  EXPECT_FALSE(pop.source.empty());
  bool head = false;
  for (const auto& g : pop.groups) head |= g.name == "head" && g.correlated && g.measured;
  EXPECT_TRUE(head);
}
