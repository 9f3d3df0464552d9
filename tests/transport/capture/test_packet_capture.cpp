#include "usolver/capture/packet_capture.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_paths.hpp"

using namespace usolver;

namespace {
template <typename T>
void put(std::ofstream& o, T v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
}  // namespace

TEST(PacketCapture, ReadsTheRealMotiveSessionsPcapng) {
  const auto path = test::shared_dir() / "data/natnet/motive-2.1/traffic.pcapng";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "needs ../shared/data/natnet/motive-2.1 (not present)";
  const auto c = read_packet_capture(path.string());
  EXPECT_EQ(c.packets, 550u);
  EXPECT_EQ(c.datagrams.size(), 550u);
  EXPECT_EQ(c.datagrams[0].src_port, 49465);
  EXPECT_EQ(c.datagrams[0].dst_port, 1510);
  EXPECT_GT(c.datagrams[0].time_ns, 1'000'000'000'000'000'000ull);  // a 2017 date
}

TEST(PacketCapture, ReadsAClassicPcapAndSkipsWhatIsNotUdp) {
  test::ScratchDir dir;
  const auto path = dir / "x.pcap";
  {
    std::ofstream o(path, std::ios::binary);
    put<std::uint32_t>(o, 0xA1B2C3D4);
    put<std::uint16_t>(o, 2), put<std::uint16_t>(o, 4), put<std::uint32_t>(o, 0), put<std::uint32_t>(o, 0);
    put<std::uint32_t>(o, 65535), put<std::uint32_t>(o, 101);  // raw IPv4
    auto packet = [&](std::uint8_t protocol) {
      const std::uint8_t ip[] = {0x45, 0, 0, 33, 0, 0, 0, 0, 64, protocol, 0, 0, 127, 0, 0, 1, 127, 0, 0, 2,
                                 0x05, 0xe6, 0x05, 0xe7, 0, 13, 0, 0, 'h', 'e', 'l', 'l', 'o'};
      put<std::uint32_t>(o, 1700000000), put<std::uint32_t>(o, 5), put<std::uint32_t>(o, sizeof ip), put<std::uint32_t>(o, sizeof ip);
      o.write(reinterpret_cast<const char*>(ip), sizeof ip);
    };
    packet(17);
    packet(6);
  }
  const auto c = read_packet_capture(path);
  EXPECT_EQ(c.packets, 2u);
  EXPECT_EQ(c.not_udp, 1u);
  ASSERT_EQ(c.datagrams.size(), 1u);
  EXPECT_EQ(c.datagrams[0].src_port, 1510);
  EXPECT_EQ(c.datagrams[0].dst_port, 1511);
  EXPECT_EQ(std::string(c.datagrams[0].payload.begin(), c.datagrams[0].payload.end()), "hello");
  EXPECT_EQ(c.datagrams[0].time_ns, 1700000000'000005000ull);
  EXPECT_EQ(to_string(c.datagrams[0].dst), "127.0.0.2");
}

TEST(PacketCapture, ABrokenFileSaysWhereAndWhat) {
  test::ScratchDir dir;
  const auto path = dir / "bad.pcapng";
  {
    std::ofstream o(path, std::ios::binary);
    put<std::uint32_t>(o, 0x0A0D0D0A), put<std::uint32_t>(o, 9999);
  }
  try {
    read_packet_capture(path);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("byte 0: a pcapng block's length (9999)"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "text.pcap") << "hello world";
  EXPECT_THROW(read_packet_capture(dir / "text.pcap"), std::exception);
}
