// Issue 30, finding "garbage calibrated": online calibration published a subject of random
// markers as calibrated at RMS 2,200 mm, a 10x giant at 5,912 mm, markers at 1e30 as "RMS 0.0
// mm", and usolver-calibrate wrote actors for them with exit 0. An actor must be a person's.
#include "usolver/fit/actor_plausibility.hpp"

#include <gtest/gtest.h>

#include <random>

#include "toy_body.hpp"

using namespace usolver;

namespace {

struct Case {
  fit::KinematicBody templ = toy::body();
  std::vector<std::string> joints{"root", "spine", "chest", "hip", "knee", "shoulder", "elbow"};
  std::vector<float> xyz;
  std::vector<std::uint8_t> seen;
  std::vector<int> picked;
  Case() {
    for (int t = 0; t < 5; ++t) {
      const auto m = toy::markers(templ, toy::pose(templ, 40 * t));
      xyz.insert(xyz.end(), m.begin(), m.end());
      picked.push_back(t);
    }
    seen.assign(xyz.size() / 3, 1);
  }
  std::string verdict(const fit::KinematicBody& body, double rms_mm = 5) const {
    std::vector<double> marker_rms(static_cast<std::size_t>(templ.markers()), rms_mm);
    marker_rms[0] = 900;  // one corrupted marker: the median is what counts
    return fit::implausibility(body, templ, joints, marker_rms, xyz.data(), seen.data(), picked);
  }
};

}  // namespace

TEST(ActorPlausibility, ARealisticActorPasses) {
  const Case c;
  EXPECT_EQ(c.verdict(c.templ), "");
  fit::KinematicBody taller = c.templ;
  for (auto& b : taller.bone_mm) b *= 1.2;
  EXPECT_EQ(c.verdict(taller), "");
}

TEST(ActorPlausibility, GarbageIsRefusedWithItsReason) {
  {
    const Case c;
    EXPECT_NE(c.verdict(c.templ, 2200).find("median marker residual 2200 mm (at most 50 mm)"), std::string::npos);
  }
  {
    Case giant;  // ten times as large about where it stands
    for (std::size_t i = 0; i < giant.xyz.size(); ++i) {
      const float centre = giant.xyz[i % 3];  // the first marker of the first frame
      giant.xyz[i] = centre + 10 * (giant.xyz[i] - centre);
    }
    EXPECT_NE(giant.verdict(giant.templ).find("more than one body can reach"), std::string::npos) << giant.verdict(giant.templ);
  }
  {
    Case point;
    for (std::size_t i = 0; i < point.xyz.size(); ++i) point.xyz[i] = 1e30f;
    EXPECT_NE(point.verdict(point.templ, 0).find("outside any capture volume"), std::string::npos) << point.verdict(point.templ, 0);
  }
  {
    Case collapsed;
    for (std::size_t i = 0; i < collapsed.xyz.size(); ++i) collapsed.xyz[i] = 500.f;
    EXPECT_NE(collapsed.verdict(collapsed.templ, 0).find("not a body's markers"), std::string::npos);
  }
  {
    Case swapped;
    fit::KinematicBody body = swapped.templ;
    body.bone_mm[4] *= 0.42;  // a femur 143 -> 60 mm after a left/right swap
    EXPECT_NE(swapped.verdict(body).find("bone knee is 176 mm, 0.42 of the template's 420 mm"), std::string::npos) << swapped.verdict(body);
  }
}
