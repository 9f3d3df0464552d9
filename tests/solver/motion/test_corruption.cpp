#include <gtest/gtest.h>

#include <numeric>

#include "usolver/motion/corruption.hpp"

using namespace usolver::motion;

namespace {

constexpr int T = 64, M = 41;

std::vector<float> clean_markers() {
  std::vector<float> x(T * M * 3);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 100.f + static_cast<float>(i % 997);
  return x;
}

std::vector<int> neighbours() {
  std::vector<int> n(M);
  for (int m = 0; m < M; ++m) n[m] = (m + 1) % M;
  return n;
}

}  // namespace

TEST(Corruption, CleanConfigChangesNothing) {
  CorruptionConfig c;
  c.sigma_occlusion = c.sigma_shift = 0;
  EXPECT_TRUE(c.clean());
  Rng rng(1);
  auto x = clean_markers();
  std::vector<std::uint8_t> observed(T * M, 0);
  corrupt_markers(c, rng, T, M, neighbours(), x.data(), observed.data());
  EXPECT_EQ(x, clean_markers());
  EXPECT_EQ(std::accumulate(observed.begin(), observed.end(), 0), T * M);
}

// Holden's noise at the paper's setting: occluded markers are exactly zero, the occluded share
// averages E[min(|N(0, 0.1)|, 0.2)] ~ 0.078, shifts stay within +-beta.
TEST(Corruption, HoldenNoiseHasThePapersStatistics) {
  CorruptionConfig c;  // sigma_o = sigma_s = 0.1, beta = 300 mm, no gaps or swaps
  Rng rng(2);
  const auto ref = clean_markers();
  double occluded = 0, shifted = 0, samples = 0, max_shift = 0;
  for (int w = 0; w < 2000; ++w) {
    auto x = ref;
    std::vector<std::uint8_t> observed(T * M);
    corrupt_markers(c, rng, T, M, neighbours(), x.data(), observed.data());
    for (int i = 0; i < T * M; ++i) {
      samples += 1;
      if (!observed[i]) {
        occluded += 1;
        EXPECT_EQ(x[i * 3], 0.f);
        EXPECT_EQ(x[i * 3 + 2], 0.f);
        continue;
      }
      double d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, static_cast<double>(std::abs(x[i * 3 + k] - ref[i * 3 + k])));
      max_shift = std::max(max_shift, d);
      shifted += d > 0;
    }
  }
  EXPECT_NEAR(occluded / samples, 0.078, 0.006);
  EXPECT_NEAR(shifted / (samples - occluded), 0.078, 0.006);
  EXPECT_LE(max_shift, 300.0);
  EXPECT_GT(max_shift, 250.0);
}

TEST(Corruption, GapsLastSeveralFramesAndSwapsExchangeNeighbours) {
  CorruptionConfig c;
  c.sigma_occlusion = c.sigma_shift = 0;
  c.gap_rate = 0.01;
  c.gap_min_frames = 8, c.gap_max_frames = 12;
  Rng rng(3);
  auto x = clean_markers();
  std::vector<std::uint8_t> observed(T * M);
  corrupt_markers(c, rng, T, M, neighbours(), x.data(), observed.data());
  int gaps = 0;
  for (int m = 0; m < M; ++m)
    for (int t = 0; t < T;) {
      if (observed[t * M + m]) { ++t; continue; }
      int length = 0;
      while (t < T && !observed[t * M + m]) ++t, ++length;
      ++gaps;
      if (t < T) {
        EXPECT_GE(length, 8);  // a gap cut by the window's end may be shorter
      }
    }
  EXPECT_GT(gaps, 5);

  CorruptionConfig s;
  s.sigma_occlusion = s.sigma_shift = 0;
  s.swap_rate = 1.0;
  s.swap_min_frames = T;  // the whole window
  auto y = clean_markers();
  corrupt_markers(s, rng, T, M, neighbours(), y.data(), observed.data());
  const auto ref = clean_markers();
  int swapped = -1;
  for (int m = 0; m < M; ++m)
    if (y[m * 3] != ref[m * 3]) swapped = m;
  ASSERT_GE(swapped, 0);
  const int a = y[((swapped + M - 1) % M) * 3] != ref[((swapped + M - 1) % M) * 3] ? (swapped + M - 1) % M : swapped;
  const int b = (a + 1) % M;
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(y[(t * M + a) * 3 + k], ref[(t * M + b) * 3 + k]);
      EXPECT_EQ(y[(t * M + b) * 3 + k], ref[(t * M + a) * 3 + k]);
    }
}
