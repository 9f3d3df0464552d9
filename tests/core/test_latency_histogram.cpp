#include "usolver/core/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace usolver;

TEST(LatencyHistogram, AgreesWithTheExactPercentilesToAMicrosecond) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> latency_us(6.0, 0.8);  // ~400 us, a long tail
  std::vector<double> samples;
  LatencyHistogram h;
  for (int i = 0; i < 100'000; ++i) {
    samples.push_back(latency_us(rng));
    h.add(samples.back());
  }
  const auto exact = summarize(samples), binned = h.summary();
  EXPECT_EQ(binned.count, exact.count);
  EXPECT_DOUBLE_EQ(binned.max, exact.max);
  for (auto [b, e] : {std::pair{binned.p50, exact.p50}, {binned.p99, exact.p99}, {binned.p999, exact.p999}}) {
    EXPECT_GE(b, e);  // the bucket's upper edge: never better than the truth
    EXPECT_LE(b, e + 1.0);
  }
}

TEST(LatencyHistogram, KeepsTheMaxAboveItsRangeAndCountsNothingWhenEmpty) {
  LatencyHistogram h;
  EXPECT_EQ(h.summary().count, 0u);
  for (int i = 0; i < 998; ++i) h.add(100.0);
  h.add(-3.0);       // a clock step backwards counts as 0
  h.add(250e6);      // 250 s, beyond the 100 s of buckets
  const auto s = h.summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_DOUBLE_EQ(s.p50, 101.0);
  EXPECT_DOUBLE_EQ(s.p999, 101.0);
  EXPECT_DOUBLE_EQ(s.max, 250e6);
  h.add(250e6);
  EXPECT_DOUBLE_EQ(h.summary().p999, 250e6);  // the overflow bucket reports the max
}

// Issue 30, finding "accounting under overload": with buckets to 100 ms only, an overloaded run
// reported p50 = p99 = max = 491.98 ms where the listener measured p50 346 ms. Past 100 ms the
// buckets are a millisecond wide, so percentiles of seconds are true to a millisecond.
TEST(LatencyHistogram, PercentilesOfSecondsAreTrueToAMillisecond) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.add(1000.0 * (100 + i) + 0.5);  // 101.0005 .. 1100.0005 ms
  const auto s = h.summary();
  EXPECT_NEAR(s.p50, 600'000.0, 1500.0);
  EXPECT_NEAR(s.p99, 1'090'000.0, 1500.0);
  EXPECT_DOUBLE_EQ(s.max, 1'100'000.5);
  EXPECT_LE(s.p999, s.max);
}
