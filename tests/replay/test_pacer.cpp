#include "usolver/replay/pacer.hpp"

#include <gtest/gtest.h>

#include "usolver/core/clock.hpp"

using namespace usolver;

// Deadlines are absolute: each is start + offset / speed, whatever the sleeps overshot.
TEST(Pacer, DeadlinesDoNotAccumulateError) {
  Pacer pacer(2.0);
  const auto first = pacer.wait_until(0);
  std::uint64_t last = first;
  for (std::uint64_t i = 1; i <= 20; ++i) {
    last = pacer.wait_until(i * 2'000'000);  // 2 ms of source time = 1 ms at 2x
    EXPECT_EQ(last - first, i * 1'000'000);
    EXPECT_GE(monotonic_ns(), last);  // never early
  }
}

TEST(Pacer, SpeedZeroDoesNotWait) {
  Pacer pacer(0);
  const auto t0 = monotonic_ns();
  pacer.wait_until(3'600'000'000'000ull);  // an hour of source time
  EXPECT_LT(monotonic_ns() - t0, 1'000'000'000ull);
}
