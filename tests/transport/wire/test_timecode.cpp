#include "usolver/wire/timecode.hpp"

#include <gtest/gtest.h>

using namespace usolver;

TEST(Timecode, CaptureFasterThanTimecodeUsesSubframes) {
  const auto t = timecode_for_frame(120 * 3661 + 4 * 5 + 3, 120.0);  // 1 h 1 min 1 s, frame 5, subframe 3
  ASSERT_TRUE(t);
  EXPECT_EQ(t->rate_num, 30u);
  EXPECT_EQ(t->subframes_per_frame, 4);
  EXPECT_EQ(t->hours, 1);
  EXPECT_EQ(t->minutes, 1);
  EXPECT_EQ(t->seconds, 1);
  EXPECT_EQ(t->frames, 5);
  EXPECT_EQ(t->subframe, 3);
}

TEST(Timecode, RatesWithoutATimecodeDivisorHaveNone) {
  EXPECT_FALSE(timecode_for_frame(10, 173.0));
  EXPECT_EQ(timecode_for_frame(10, 175.0)->subframes_per_frame, 7);  // Qualisys 175 Hz = 25 fps x 7
  EXPECT_FALSE(timecode_for_frame(10, 0.0));
  ASSERT_TRUE(timecode_for_frame(10, 100.0));
  EXPECT_EQ(timecode_for_frame(10, 100.0)->rate_num, 25u);
  EXPECT_EQ(timecode_for_frame(49, 24.0)->seconds, 2);
}
