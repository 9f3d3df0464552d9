#include "usolver/core/printable.hpp"

#include <gtest/gtest.h>

using namespace usolver;

// Text from files and the wire reaches the log without its control bytes (a C3D's parameter
// names once put raw escape sequences into the log).
TEST(Printable, ControlBytesAreEscapedAndLongTextCut) {
  EXPECT_EQ(printable("LFHD"), "LFHD");
  EXPECT_EQ(printable(std::string("a\x1b[2Jb\n", 7)), "a\\x1b[2Jb\\x0a");
  EXPECT_EQ(printable(std::string(1, '\0')), "\\x00");
  EXPECT_EQ(printable("\xff"), "\\xff");
  EXPECT_EQ(printable(std::string(100, 'x'), 10), std::string(10, 'x') + "...");
}
