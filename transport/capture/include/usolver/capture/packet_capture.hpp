#pragma once
// UDP datagrams out of a packet capture (pcap or pcapng, as tcpdump and Wireshark write them):
// what usolver-ingest dump decodes and the NatNet tests replay.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace usolver {

struct UdpDatagram {
  std::uint64_t time_ns = 0;  ///< capture timestamp, ns since Unix epoch
  std::array<std::uint8_t, 4> src{}, dst{};
  std::uint16_t src_port = 0, dst_port = 0;
  std::vector<std::uint8_t> payload;
};

struct PacketCapture {
  std::vector<UdpDatagram> datagrams;  ///< UDP over IPv4, in capture order
  std::uint64_t packets = 0;           ///< every captured packet
  std::uint64_t not_udp = 0;           ///< other protocols (TCP, ARP, IPv6, ...), skipped
  std::uint64_t fragments = 0;         ///< IPv4 fragments, skipped (not reassembled)
  std::uint64_t truncated = 0;         ///< captured shorter than the datagram (snap length), skipped
};

/// Reads every UDP datagram of a pcap or pcapng file. Throws BadInputError naming the file and
/// the byte offset when it is neither, or its blocks are broken.
PacketCapture read_packet_capture(const std::string& path);

/// "a.b.c.d"
std::string to_string(const std::array<std::uint8_t, 4>& ipv4);

}  // namespace usolver
