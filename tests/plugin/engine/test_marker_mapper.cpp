#include "usolver/plugin/marker_mapper.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "usolver/motion/marker_trajectories.hpp"

using namespace usolver;

namespace {
MarkerFrame frame(std::vector<std::string> names) {
  MarkerFrame f;
  f.names = std::move(names);
  for (std::size_t i = 0; i < f.names.size(); ++i) f.positions_mm.push_back({float(i + 1), 0, 0});
  f.validity.assign(f.names.size(), MarkerValidity::valid);
  return f;
}
}  // namespace

TEST(MarkerMapper, StripsSubjectPrefixes) {
  EXPECT_EQ(strip_subject_prefix("Bastian:LFHD"), "LFHD");
  EXPECT_EQ(strip_subject_prefix("male:RFHD"), "RFHD");
  EXPECT_EQ(strip_subject_prefix("*0"), "*0");
  EXPECT_EQ(canonical_marker_label("A:B:lfhd"), "LFHD");
}

// Live and offline match labels by one rule: "A:B:LFHD" used to map live (last ':') but not
// offline (first ':').
TEST(MarkerMapper, LiveAndOfflineMatchLabelsAlike) {
  MarkerMapper live({"LFHD", "C7"});
  float p[6];
  std::uint8_t o[2];
  EXPECT_EQ(live.map(frame({"A:B:LFHD", "x:c7"}), p, o).observed, 2);
  motion::MarkerTrajectories offline;
  offline.labels = {"A:B:LFHD", "x:c7"};
  EXPECT_EQ(offline.find("LFHD"), 0);
  EXPECT_EQ(offline.find("lfhd"), 0);
  EXPECT_EQ(offline.find("C7"), 1);
  EXPECT_EQ(offline.find("RFHD"), -1);
}

TEST(MarkerMapper, MapsByNameInAnyOrderAndCase) {
  MarkerMapper m({"LFHD", "RFHD", "C7"});
  float p[9];
  std::uint8_t o[3];
  const auto r = m.map(frame({"Male:C7", "male:lfhd", "RBAC-1", "*0"}), p, o);
  EXPECT_EQ(r.observed, 2);
  EXPECT_EQ(r.unknown, 2);
  EXPECT_EQ(o[0], 1);
  EXPECT_FLOAT_EQ(p[0], 2.f);  // lfhd was the second label
  EXPECT_EQ(o[1], 0);          // RFHD missing = unobserved, zeros
  EXPECT_FLOAT_EQ(p[3], 0.f);
  EXPECT_FLOAT_EQ(p[6], 1.f);
  auto unknown = m.take_new_unknown_labels();
  EXPECT_EQ(unknown, (std::vector<std::string>{"RBAC-1", "*0"}));
  m.map(frame({"Male:C7", "male:lfhd", "RBAC-1", "*0", "extra"}), p, o);
  EXPECT_EQ(m.take_new_unknown_labels(), std::vector<std::string>{"extra"});  // reported once each
}

TEST(MarkerMapper, DuplicatesOccludedAndNanAreNotObserved) {
  MarkerMapper m({"A", "B", "C"});
  auto f = frame({"A", "A", "B", "C"});
  f.validity[2] = MarkerValidity::occluded;
  f.positions_mm[3].y = std::numeric_limits<float>::infinity();
  float p[9];
  std::uint8_t o[3];
  const auto r = m.map(f, p, o);
  EXPECT_EQ(r.duplicates, 1);
  EXPECT_EQ(r.non_finite, 1);
  EXPECT_EQ(r.observed, 1);
  EXPECT_FLOAT_EQ(p[0], 1.f);  // the first A wins
  EXPECT_EQ(o[1], 0);
  EXPECT_EQ(o[2], 0);
  EXPECT_FLOAT_EQ(p[7], 0.f);
}

// Issue 21, finding 2: 800 frames of 1,024 new unknown labels each once wrote 819,200 log lines.
// At most max_reported_unknown names are ever handed out to be logged; the rest are counted.
TEST(MarkerMapper, UnknownLabelNamesToLogAreBounded) {
  MarkerMapper m({"LFHD"});
  float p[3];
  std::uint8_t o[1];
  std::size_t named = 0;
  for (int f = 0; f < 20; ++f) {
    std::vector<std::string> names{"LFHD"};
    for (int k = 0; k < 100; ++k) names.push_back("junk" + std::to_string(f) + "_" + std::to_string(k));
    EXPECT_EQ(m.map(frame(names), p, o).unknown, 100);  // every one still counted
    named += m.take_new_unknown_labels().size();
  }
  EXPECT_EQ(named, MarkerMapper::max_reported_unknown);
  EXPECT_TRUE(m.unknown_log_full());
}

// Issue 30, finding "absurd but finite markers": one marker at 1e20 mm gave joint translations of
// 7.75e18 mm, one 1 km away moved the joints 31.5 m. Past the capture volume a marker is missing.
TEST(MarkerMapper, MarkersBeyondTheCaptureVolumeAreMissingAndCounted) {
  MarkerMapper m({"A", "B", "C"}, 20'000.f);
  MarkerFrame f = frame({"A", "B", "C"});
  f.positions_mm[1] = {1e20f, 0, 0};
  f.positions_mm[2] = {0, 1e6f, 0};  // 1 km
  float xyz[9];
  std::uint8_t seen[3];
  const auto r = m.map(f, xyz, seen);
  EXPECT_EQ(r.out_of_range, 2);
  EXPECT_EQ(r.observed, 1);
  EXPECT_EQ(seen[0], 1);
  EXPECT_EQ(seen[1], 0);
  EXPECT_EQ(seen[2], 0);
  EXPECT_EQ(xyz[3], 0.f);  // a missing slot holds zeros, never the wild value
  MarkerMapper unlimited({"A", "B", "C"});
  EXPECT_EQ(unlimited.map(f, xyz, seen).out_of_range, 0);
}
