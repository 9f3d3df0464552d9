#include "usolver/plugin/window_ring.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

using namespace usolver;

namespace {
Admission push(WindowRing& r, std::int64_t n) {
  const float p[3] = {float(n), 0, 0};
  const std::uint8_t o[1] = {1};
  return r.push(FrameStamp{n, 0, 0, std::nullopt}, p, o);
}
}  // namespace

TEST(WindowRing, WindowIsContiguousOldestFirst) {
  WindowRing r(4, 1);
  for (int n = 1; n <= 10; ++n) EXPECT_EQ(push(r, n).kind, Admission::appended);
  const auto w = r.window();
  for (int f = 0; f < 4; ++f) {
    EXPECT_FLOAT_EQ(w.position(f, 0)[0], float(7 + f));
    EXPECT_EQ(r.stamp(f).frame_number, 7 + f);
  }
  EXPECT_EQ(r.filled(), 4);
}

TEST(WindowRing, ShortGapsBecomeUnobservedFrames) {
  WindowRing r(4, 1);
  push(r, 1);
  const auto a = push(r, 4);
  EXPECT_EQ(a.gap, 2);
  const auto w = r.window();
  EXPECT_TRUE(w.is_observed(0, 0));  // frame 1
  EXPECT_FALSE(w.is_observed(1, 0));
  EXPECT_FALSE(w.is_observed(2, 0));
  EXPECT_TRUE(w.is_observed(3, 0));
  EXPECT_EQ(r.stamp(2).frame_number, 3);
}

TEST(WindowRing, DuplicatesOutOfOrderAndRestarts) {
  WindowRing r(4, 1);
  for (int n = 100; n <= 105; ++n) push(r, n);
  EXPECT_EQ(push(r, 105).kind, Admission::duplicate);
  EXPECT_EQ(push(r, 103).kind, Admission::out_of_order);
  EXPECT_EQ(push(r, 1).kind, Admission::restarted);  // the source started over
  EXPECT_EQ(r.filled(), 1);
  EXPECT_FALSE(r.window().is_observed(2, 0));
  const auto long_gap = push(r, 50);  // a jump past the window is a restart, not 48 dropped frames
  EXPECT_EQ(long_gap.kind, Admission::restarted);
  EXPECT_EQ(long_gap.gap, 0);
  EXPECT_EQ(r.filled(), 1);
  EXPECT_EQ(push(r, 53).gap, 2);  // the longest gap still filled in: T - 2
}

// Frame numbers are untrusted input: the int64 extremes in any order never overflow (the old
// `n - newest - 1` did, and its gap loop then ran ~10^18 times) and never report a wild gap.
TEST(WindowRing, ExtremeFrameNumbersRestartWithoutOverflow) {
  constexpr auto lo = std::numeric_limits<std::int64_t>::min(), hi = std::numeric_limits<std::int64_t>::max();
  const std::vector<std::vector<std::int64_t>> sequences = {
      {-100, hi}, {1, hi}, {lo, hi}, {hi, lo}, {hi, -100, hi}, {lo, lo + 3}, {hi - 3, hi}, {0, hi, 0}};
  for (const auto& seq : sequences) {
    WindowRing r(4, 1);
    SCOPED_TRACE(::testing::PrintToString(seq));
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const auto a = push(r, seq[k]);
      EXPECT_GE(a.gap, 0);
      EXPECT_LT(a.gap, 4);
      if (k == 0) continue;
      // seq[k] - seq[k - 1] == 3, without the overflow this test is about
      const bool three_ahead = seq[k] > seq[k - 1] && static_cast<std::uint64_t>(seq[k]) - static_cast<std::uint64_t>(seq[k - 1]) == 3;
      if (three_ahead) {
        EXPECT_EQ(a.gap, 2);  // near the extremes, still a gap
      } else {
        EXPECT_EQ(a.kind, Admission::restarted);
      }
    }
    EXPECT_EQ(r.stamp(3).frame_number, seq.back());
  }
}
