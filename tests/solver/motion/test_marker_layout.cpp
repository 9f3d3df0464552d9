#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/skeleton_profile.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::motion;

TEST(MarkerLayout, DefaultIsTheCalibratedCmu41Set) {
  const MarkerLayout layout = load_marker_layout(default_marker_layout_path());
  EXPECT_EQ(layout.size(), 41);
  EXPECT_EQ(layout.names().front(), "LFHD");
  EXPECT_NE(layout.calibration.find("usolver-data layout-stats"), std::string::npos);  // how it was made
  const auto profile = load_skeleton_profile(default_skeleton_profile_path());
  const BoundLayout b = bind_layout(layout, profile.joints);
  EXPECT_EQ(b.size(), 41);
  for (const auto& m : layout.markers) {
    SCOPED_TRACE(m.name);
    EXPECT_GE(m.residual_mm, 0);            // calibrated
    EXPECT_GT(m.offset_mm.norm(), 1.0);     // a real offset, not the template's zero
    EXPECT_LT(m.offset_mm.norm(), 450.0);   // and on its own segment
  }
  // The wand markers that go at arbitrary heights vary most along their segment (Z at rest), the
  // head band moves as one, and the belt widens symmetrically.
  for (const auto& m : layout.markers)
    if (m.name == "LTHI" || m.name == "RSHN") {
      EXPECT_GE(m.sigma_mm.z(), 40) << m.name;
      EXPECT_GT(m.sigma_mm.z(), 2 * m.sigma_mm.y()) << m.name;
    }
  ASSERT_NE(layout.group("head"), nullptr);
  EXPECT_GE(layout.group("head")->shared.minCoeff(), 0.5);
  ASSERT_NE(layout.group("waist"), nullptr);
  EXPECT_TRUE(layout.group("waist")->mirror_y);
}

TEST(MarkerLayout, SavesAndLoadsTheSameLayout) {
  test::ScratchDir dir;
  MarkerLayout a{"x", "cmu-asf-23", "by hand",
                 {{"M1", "root", Vec3(1.25, -2.5, 3), Vec3(12, 4, 40), "belt", 1.5}, {"M2", "head", Vec3(0, 0, 100), Vec3::Constant(5), "", -1}},
                 {{"belt", Vec3(0.5, 0.25, 1), true}}};
  save_marker_layout(a, dir / "l.json");
  const MarkerLayout b = load_marker_layout(dir / "l.json");
  ASSERT_EQ(b.size(), 2);
  EXPECT_EQ(b.calibration, "by hand");
  EXPECT_EQ(b.markers[0].joint, "root");
  EXPECT_TRUE(b.markers[0].offset_mm.isApprox(a.markers[0].offset_mm));
  EXPECT_TRUE(b.markers[0].sigma_mm.isApprox(Vec3(12, 4, 40)));
  EXPECT_EQ(b.markers[0].group, "belt");
  ASSERT_EQ(b.groups.size(), 1u);
  EXPECT_TRUE(b.groups[0].shared.isApprox(Vec3(0.5, 0.25, 1)));
  EXPECT_TRUE(b.groups[0].mirror_y);
  EXPECT_TRUE(b.markers[1].group.empty());
  EXPECT_DOUBLE_EQ(b.markers[1].residual_mm, -1);
}

TEST(MarkerLayout, BadLayoutsNameTheEntry) {
  test::ScratchDir dir;
  std::ofstream(dir / "a.json") << R"({"name": "x", "skeleton": "s", "markers": [{"name": "M1", "joint": "root", "offset_mm": [1, 2]}]})";
  try {
    load_marker_layout(dir / "a.json");
    FAIL();
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("marker M1: offset_mm: expected [x, y, z] (three finite numbers), got 2 numbers"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "b.json") << "{ not json";
  EXPECT_THROW(load_marker_layout(dir / "b.json"), BadInputError);
  std::ofstream(dir / "c.json") << R"({"name": "x", "skeleton": "s", "markers": [{"name": "M1", "joint": "root", "offset_mm": [1, 2, 3], "group": "band"}]})";
  EXPECT_THROW(load_marker_layout(dir / "c.json"), BadInputError);  // a group that is not declared
  MarkerLayout l{"x", "s", "", {{"M1", "tail", Vec3::Zero(), Vec3::Constant(1), "", -1}}, {}};
  EXPECT_THROW(bind_layout(l, {"root", "head"}), BadInputError);
}
