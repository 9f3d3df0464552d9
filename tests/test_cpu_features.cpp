#include "usolver/transport/cpu_features.hpp"

#include <gtest/gtest.h>

using namespace usolver;

// "auto" builds for what the building machine runs, and the tests run where they were built: a
// feature reported missing here would make every tool refuse to start.
TEST(CpuFeatures, TheMachineThatBuiltTheTestsLacksNothing) {
  EXPECT_STREQ(missing_cpu_features(), "");
  EXPECT_TRUE(cpu_checked_at_start);
}
