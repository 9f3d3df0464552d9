#include "usolver/core/marker_label.hpp"

#include <gtest/gtest.h>

using namespace usolver;

TEST(MarkerLabel, ThePrefixEndsAtTheLastColonAndCaseIsIgnored) {
  EXPECT_EQ(strip_subject_prefix("Bastian:LFHD"), "LFHD");
  EXPECT_EQ(strip_subject_prefix("A:B:LFHD"), "LFHD");
  EXPECT_EQ(strip_subject_prefix("*0"), "*0");
  EXPECT_EQ(strip_subject_prefix("trailing:"), "");
  EXPECT_EQ(canonical_marker_label("A:B:lfhd"), "LFHD");
  EXPECT_EQ(canonical_marker_label("male:RFhd"), "RFHD");
}
