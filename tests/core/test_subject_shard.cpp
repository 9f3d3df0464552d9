#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "usolver/core/subject_shard.hpp"

using namespace usolver;

TEST(SubjectShard, StableAcrossRunsAndSpreadOverWorkers) {
  // Fixed values: workers on other machines and builds must agree on them.
  EXPECT_EQ(subject_shard("", 7), static_cast<int>(14695981039346656037ull % 7));
  EXPECT_EQ(subject_shard("anything", 1), 0);
  EXPECT_EQ(subject_shard("anything", 0), 0);
  std::vector<int> per_worker(4);
  for (int i = 0; i < 400; ++i) {
    const int s = subject_shard("actor-" + std::to_string(i), 4);
    ASSERT_GE(s, 0);
    ASSERT_LT(s, 4);
    ++per_worker[s];
    EXPECT_EQ(s, subject_shard("actor-" + std::to_string(i), 4));
  }
  for (const int n : per_worker) EXPECT_GT(n, 60);  // near 100 each
}
