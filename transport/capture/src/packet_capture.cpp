#include "usolver/capture/packet_capture.hpp"

#include <fstream>
#include <iterator>

#include "byte_reader.hpp"
#include "usolver/core/errors.hpp"

namespace usolver {

namespace {

using capture_detail::ByteReader;

constexpr std::uint32_t pcapng_section = 0x0A0D0D0A, pcapng_interface = 1, pcapng_enhanced = 6, pcapng_simple = 3;
constexpr std::uint32_t pcap_us = 0xA1B2C3D4, pcap_ns = 0xA1B23C4D;

std::uint16_t be16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] << 8 | p[1]); }

// One link-layer packet: strips the link header, keeps IPv4 UDP.
void add_packet(PacketCapture& out, std::uint32_t link_type, const std::uint8_t* p, std::size_t n, std::uint64_t time_ns) {
  ++out.packets;
  std::size_t ip = 0;
  switch (link_type) {
    case 1: {  // Ethernet, with up to two VLAN tags
      if (n < 14) return void(++out.not_udp);
      std::size_t at = 12;
      std::uint16_t type = be16(p + at);
      while ((type == 0x8100 || type == 0x88a8) && at + 6 <= n) at += 4, type = be16(p + at);
      if (type != 0x0800) return void(++out.not_udp);
      ip = at + 2;
      break;
    }
    case 0: case 108: ip = 4; break;  // BSD loopback
    case 101: case 228: ip = 0; break;  // raw IPv4
    case 113: if (n < 16 || be16(p + 14) != 0x0800) return void(++out.not_udp); ip = 16; break;  // Linux cooked
    default: return void(++out.not_udp);
  }
  if (n < ip + 20 || (p[ip] >> 4) != 4) return void(++out.not_udp);
  const std::size_t ihl = (p[ip] & 15u) * 4u;
  if (ihl < 20 || n < ip + ihl + 8) return void(++out.truncated);
  if (p[ip + 9] != 17) return void(++out.not_udp);
  if (be16(p + ip + 6) & 0x3fff) return void(++out.fragments);
  const std::uint8_t* udp = p + ip + ihl;
  const std::size_t udp_len = be16(udp + 4);
  if (udp_len < 8) return void(++out.truncated);
  if (ip + ihl + udp_len > n) return void(++out.truncated);
  UdpDatagram d;
  d.time_ns = time_ns;
  std::copy(p + ip + 12, p + ip + 16, d.src.begin());
  std::copy(p + ip + 16, p + ip + 20, d.dst.begin());
  d.src_port = be16(udp);
  d.dst_port = be16(udp + 2);
  d.payload.assign(udp + 8, udp + udp_len);
  out.datagrams.push_back(std::move(d));
}

[[noreturn]] void broken(const std::string& path, std::size_t offset, const std::string& what) {
  throw BadInputError(path + ": byte " + std::to_string(offset) + ": " + what);
}

PacketCapture read_pcapng(const std::string& path, const std::vector<std::uint8_t>& b) {
  PacketCapture out;
  struct Interface {
    std::uint32_t link_type = 1;
    std::uint64_t ticks_per_s = 1'000'000;
  };
  std::vector<Interface> interfaces;
  std::size_t at = 0;
  while (at < b.size()) {
    ByteReader r(b.data() + at, b.size() - at);
    const auto type = r.read<std::uint32_t>();
    const auto length = r.read<std::uint32_t>();
    if (!r.ok() || length < 12 || length % 4 != 0 || length > b.size() - at)
      broken(path, at, "a pcapng block's length (" + std::to_string(length) + ") does not fit the file");
    const std::uint8_t* body = b.data() + at + 8;
    const std::size_t body_len = length - 12;
    if (type == pcapng_section) {
      if (body_len < 4 || body[0] != 0x4D || body[1] != 0x3C) broken(path, at, "only little-endian pcapng sections are read");
      interfaces.clear();
    } else if (type == pcapng_interface) {
      ByteReader ir(body, body_len);
      Interface i;
      i.link_type = ir.read<std::uint16_t>();
      ir.skip(6);
      while (ir.ok() && ir.remaining() >= 4) {  // options: if_tsresol (9) changes the clock
        const auto code = ir.read<std::uint16_t>(), len = ir.read<std::uint16_t>();
        if (code == 0) break;
        if (code == 9 && len >= 1) {
          const auto v = ir.read<std::uint8_t>();
          i.ticks_per_s = 1;
          for (int k = 0; k < (v & 0x7f); ++k) i.ticks_per_s *= (v & 0x80) ? 2 : 10;
          ir.skip(((len + 3u) & ~3u) - 1);
        } else {
          ir.skip((len + 3u) & ~3u);
        }
      }
      interfaces.push_back(i);
    } else if (type == pcapng_enhanced) {
      ByteReader er(body, body_len);
      const auto iface = er.read<std::uint32_t>();
      const std::uint64_t ts_high = er.read<std::uint32_t>();
      const std::uint64_t ts = ts_high << 32 | er.read<std::uint32_t>();
      const auto captured = er.read<std::uint32_t>();
      er.skip(4);  // original length
      if (!er.ok() || captured > er.remaining()) broken(path, at, "an enhanced packet block's captured length does not fit it");
      if (iface >= interfaces.size()) broken(path, at, "a packet names interface " + std::to_string(iface) + ", which no block describes");
      const auto& i = interfaces[iface];
      const auto ns = i.ticks_per_s >= 1'000'000'000 ? ts / (i.ticks_per_s / 1'000'000'000)
                                                     : ts * (1'000'000'000 / i.ticks_per_s);
      add_packet(out, i.link_type, body + 20, captured, ns);
    } else if (type == pcapng_simple) {
      if (interfaces.empty()) broken(path, at, "a simple packet block before any interface block");
      ByteReader sr(body, body_len);
      const auto original = sr.read<std::uint32_t>();
      add_packet(out, interfaces[0].link_type, body + 4, std::min<std::size_t>(original, body_len - 4), 0);
    }  // name resolution, statistics and custom blocks carry no packets
    at += length;
  }
  return out;
}

PacketCapture read_pcap(const std::string& path, const std::vector<std::uint8_t>& b) {
  PacketCapture out;
  ByteReader r(b.data(), b.size());
  const auto magic = r.read<std::uint32_t>();
  const bool ns = magic == pcap_ns;
  r.skip(16);
  const auto link_type = r.read<std::uint32_t>() & 0xffff;
  if (!r.ok()) broken(path, 0, "the pcap header is cut off");
  while (r.remaining() > 0) {
    const auto at = r.position();
    const std::uint64_t s = r.read<std::uint32_t>(), sub = r.read<std::uint32_t>();
    const auto captured = r.read<std::uint32_t>();
    r.skip(4);  // original length
    if (!r.ok() || captured > r.remaining()) broken(path, at, "a packet record's captured length does not fit the file");
    add_packet(out, link_type, b.data() + r.position(), captured, s * 1'000'000'000 + (ns ? sub : sub * 1000));
    r.skip(captured);
  }
  return out;
}

}  // namespace

PacketCapture read_packet_capture(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInputError(path + ": cannot open");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ByteReader r(bytes.data(), bytes.size());
  const auto magic = r.read<std::uint32_t>();
  if (!r.ok()) throw BadInputError(path + ": too short for a packet capture (" + std::to_string(bytes.size()) + " bytes)");
  if (magic == pcapng_section) return read_pcapng(path, bytes);
  if (magic == pcap_us || magic == pcap_ns) return read_pcap(path, bytes);
  if (magic == 0xD4C3B2A1 || magic == 0x4D3CB2A1) throw BadInputError(path + ": a big-endian pcap file; only little-endian ones are read");
  throw BadInputError(path + ": not a pcap or pcapng file (its first four bytes are no capture's magic number)");
}

std::string to_string(const std::array<std::uint8_t, 4>& a) {
  return std::to_string(a[0]) + "." + std::to_string(a[1]) + "." + std::to_string(a[2]) + "." + std::to_string(a[3]);
}

}  // namespace usolver
