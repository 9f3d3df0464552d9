#include "usolver/core/markup_escape.hpp"

#include <gtest/gtest.h>

TEST(MarkupEscape, TheFourSpecialCharactersBecomeEntities) {
  EXPECT_EQ(usolver::escape_markup("Actor:R&D <\"x\"> LFHD"), "Actor:R&amp;D &lt;&quot;x&quot;&gt; LFHD");
  EXPECT_EQ(usolver::escape_markup("plain'text"), "plain'text");
}
