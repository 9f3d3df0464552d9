#include "usolver/plugin/window_ring.hpp"

#include <gtest/gtest.h>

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
  const auto long_gap = push(r, 50);
  EXPECT_EQ(long_gap.gap, 48);
  EXPECT_EQ(r.filled(), 1);
}
