#include "usolver/motion/savitzky_golay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using usolver::motion::savitzky_golay;
using usolver::motion::SavitzkyGolay;

// A polynomial of the filter's order passes unchanged, centred or causal, ends included.
TEST(SavitzkyGolay, KeepsAPolynomialOfItsOrderExactly) {
  for (bool causal : {false, true}) {
    std::vector<float> v;
    for (int t = 0; t < 40; ++t) v.push_back(0.5f * t * t - 3.f * t + 7.f), v.push_back(2.f * t);
    const std::vector<float> before = v;
    savitzky_golay({9, 2, causal}, 40, 2, v);
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(v[i], before[i], 1e-3) << i << (causal ? " causal" : " centred");
  }
}

// Alternating noise on a line is what it takes out; the causal filter uses no later frame.
TEST(SavitzkyGolay, SmoothsNoiseAndTheCausalOneIgnoresTheFuture) {
  std::vector<float> v;
  for (int t = 0; t < 60; ++t) v.push_back(static_cast<float>(t + (t % 2 ? 3 : -3)));
  std::vector<float> centred = v;
  savitzky_golay({15, 2, false}, 60, 1, centred);
  for (int t = 20; t < 40; ++t) EXPECT_NEAR(centred[t], t, 0.5) << t;
  std::vector<float> a = v, b = v;
  b[50] += 100;  // a change at frame 50 ...
  savitzky_golay({15, 2, true}, 60, 1, a);
  savitzky_golay({15, 2, true}, 60, 1, b);
  for (int t = 0; t < 50; ++t) EXPECT_EQ(a[t], b[t]) << t;  // ... reaches no earlier frame
  EXPECT_NE(a[50], b[50]);
}

TEST(SavitzkyGolay, RefusesAnEvenWindowOrATooHighOrder) {
  std::vector<float> v(20, 1.f);
  EXPECT_THROW(savitzky_golay({8, 2, false}, 20, 1, v), std::invalid_argument);
  EXPECT_THROW(savitzky_golay({5, 5, false}, 20, 1, v), std::invalid_argument);
}
