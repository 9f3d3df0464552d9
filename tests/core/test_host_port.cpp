#include "usolver/core/host_port.hpp"

#include <gtest/gtest.h>

using usolver::parse_host_port;

TEST(HostPort, SplitsHostAndPortAndSaysWhatIsWrong) {
  EXPECT_EQ(parse_host_port("127.0.0.1:39539", "--to").port, 39539);
  EXPECT_EQ(parse_host_port("10.0.0.5", "--to").host, "10.0.0.5");
  EXPECT_EQ(parse_host_port("10.0.0.5", "--to").port, 0);
  for (const char* bad : {"h:0", "h:65536", "h:12x", "h:", "h:-1"}) {
    try {
      parse_host_port(bad, "--to");
      FAIL() << bad;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("--to: expected a port from 1 to 65535"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(parse_host_port(":80", "--to"), std::exception);
}
