// Issue 30, finding 1: a peer with no key sent a ZMTP greeting, then declared one 1 GiB frame, and
// usolver-live held the memory until it closed (three peers: RSS 13 MB -> 3.17 GB). Every socket
// now caps what a peer may declare; ZeroMQ disconnects it at the frame's header.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "usolver/transport/curve_keys.hpp"
#include "usolver/transport/peer_limits.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/transport/subscriber.hpp"
#include "usolver/wire/codec.hpp"

using namespace usolver;
using namespace std::chrono_literals;

namespace {

long resident_kb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

int port_of(const std::string& endpoint) { return std::stoi(endpoint.substr(endpoint.rfind(':') + 1)); }

// A ZMTP 3.0 greeting (RFC 23): signature, version 3.0, mechanism, as-server, filler.
std::vector<char> greeting(const char* mechanism) {
  std::vector<char> g(64, 0);
  g[0] = static_cast<char>(0xFF);
  g[9] = 0x7F;
  g[10] = 3;
  std::memcpy(&g[12], mechanism, std::strlen(mechanism));
  return g;
}

// A raw TCP peer that speaks just enough ZMTP to declare one huge frame, then streams its body.
// Returns true when the other side hung up before `body_bytes` went through (within 5 s).
bool declared_huge_frame_is_cut_off(int fd, const char* mechanism, std::size_t body_bytes) {
  const auto g = greeting(mechanism);
  if (::send(fd, g.data(), g.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(g.size())) return true;
  unsigned char header[9] = {0x02};  // a long frame: 8-byte big-endian size
  const std::uint64_t size = std::uint64_t{1} << 30;
  for (int i = 0; i < 8; ++i) header[1 + i] = static_cast<unsigned char>(size >> (56 - 8 * i));
  if (::send(fd, header, sizeof header, MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof header)) return true;
  timeval tv{0, 100'000};
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  const std::vector<char> chunk(1 << 20, 0);
  std::size_t sent = 0;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (sent < body_bytes && std::chrono::steady_clock::now() < deadline) {
    const ssize_t n = ::send(fd, chunk.data(), chunk.size(), MSG_NOSIGNAL);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) continue;
    if (n <= 0) return true;  // EPIPE / ECONNRESET: disconnected
    sent += static_cast<std::size_t>(n);
  }
  return false;
}

int tcp_socket() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  return fd;
}

sockaddr_in loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

}  // namespace

namespace {

// A raw peer of `pub` (speaking `mechanism`) declares a 1 GiB frame: it is cut off, and the
// publisher does not hold the declared frame's memory.
void expect_huge_frame_refused(const Publisher& pub, const char* mechanism) {
  const long before_kb = resident_kb();
  const int fd = tcp_socket();
  const auto addr = loopback(port_of(pub.endpoint()));
  ASSERT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  EXPECT_TRUE(declared_huge_frame_is_cut_off(fd, mechanism, 64u << 20));
  ::close(fd);
  EXPECT_LT(resident_kb() - before_kb, 16 * 1024) << "the publisher held the declared frame's memory";
}

}  // namespace

TEST(PeerLimits, APeerDeclaringAHugeFrameToAPublisherIsDisconnectedAndCostsNoMemory) {
  zmq::context_t ctx(1);
  expect_huge_frame_refused(Publisher(ctx, "tcp://127.0.0.1:*"), "NULL");
}

TEST(PeerLimits, ACurveServerDisconnectsAHugeFrameBeforeAuthentication) {
  zmq::context_t ctx(1);
  expect_huge_frame_refused(Publisher(ctx, "tcp://127.0.0.1:*", SocketSecurity::curve_server(generate_curve_key_pair())), "CURVE");
}

TEST(PeerLimits, ASourceDeclaringAHugeFrameToASubscriberIsDisconnected) {
  const int listener = tcp_socket();
  auto addr = loopback(0);
  ASSERT_EQ(::bind(listener, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(listener, 4), 0);
  socklen_t len = sizeof addr;
  ASSERT_EQ(::getsockname(listener, reinterpret_cast<sockaddr*>(&addr), &len), 0);
  zmq::context_t ctx(1);
  Subscriber sub(ctx, "tcp://127.0.0.1:" + std::to_string(ntohs(addr.sin_port)));
  const long before_kb = resident_kb();
  timeval tv{5, 0};
  ::setsockopt(listener, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const int fd = ::accept(listener, nullptr, nullptr);
  ASSERT_GE(fd, 0) << "the subscriber never connected";
  EXPECT_TRUE(declared_huge_frame_is_cut_off(fd, "NULL", 64u << 20));
  ::close(fd);
  ::close(listener);
  EXPECT_LT(resident_kb() - before_kb, 16 * 1024);
}

// The cap must leave room for the largest legitimate message: a MarkerFrame at the decoder's
// marker limit with long labels.
TEST(PeerLimits, TheLargestLegitimateMarkerFrameFitsWithAMargin) {
  MarkerFrame f;
  f.subject = std::string(63, 's');
  for (std::size_t i = 0; i < max_markers_per_frame; ++i) {
    f.names.push_back(std::string(256, 'a' + static_cast<char>(i % 26)) + std::to_string(i));
    f.positions_mm.push_back({1e6f, -1e6f, 1e6f});
    f.validity.push_back(MarkerValidity::valid);
  }
  Encoder enc;
  const auto bytes = enc.encode(f);
  EXPECT_LT(static_cast<std::int64_t>(bytes.size) * 2, max_data_message_bytes) << bytes.size << " bytes";
}

namespace {

// True when the peer closed `fd` (EOF or a reset), waiting up to `patience`.
bool closed_by_peer(int fd, std::chrono::milliseconds patience) {
  timeval tv{0, static_cast<suseconds_t>(std::chrono::microseconds(patience).count())};
  if (patience >= 1s) tv = {static_cast<time_t>(patience.count() / 1000), static_cast<suseconds_t>((patience.count() % 1000) * 1000)};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char buffer[256];
  for (;;) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n == 0) return true;
    if (n < 0) return errno == ECONNRESET;  // EAGAIN: still open after `patience`
  }
}

}  // namespace

// Issue 30, finding 5: 1,100 idle TCP connections under `ulimit -n 1024` left usolver-live
// spinning on accept, an admitted receiver getting nothing. A listening socket holds at most
// max_connections_per_socket; past it the ones that never finished a handshake go first, and a
// peer that never finishes one is disconnected after handshake_timeout_ms anyway.
TEST(PeerLimits, IdleConnectionsPastTheCapAreCutAndAdmittedPeersStillServed) {
  zmq::context_t ctx(1);
  Publisher pub(ctx, "tcp://127.0.0.1:*");
  const auto addr = loopback(port_of(pub.endpoint()));
  Subscriber receiver(ctx, pub.endpoint(), {"pose/"});
  const std::uint8_t payload[] = {7};
  ReceivedMessage m;
  bool served = false;
  for (int i = 0; i < 300 && !served; ++i) {
    pub.send("pose/a", {payload, 1});
    served = receiver.receive(m, 10ms);
  }
  ASSERT_TRUE(served);
  (void)pub.take_new_subscriptions();  // the receiver's own
  const int flood = max_connections_per_socket + 24;
  std::vector<int> idle;
  for (int i = 0; i < flood; ++i) {
    const int fd = tcp_socket();
    ASSERT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
    idle.push_back(fd);
  }
  int resubscribed = 0;  // a receiver whose connection was cut reconnects and subscribes again
  for (int i = 0; i < 50; ++i) {  // the owner's loop: the guard is serviced as it sends
    resubscribed += pub.take_new_subscriptions();
    std::this_thread::sleep_for(10ms);
  }
  int cut = 0;
  for (const int fd : idle) cut += closed_by_peer(fd, 1ms) ? 1 : 0;
  EXPECT_GE(cut, 24) << "connections past the cap were kept";
  EXPECT_LT(cut, flood) << "every idle connection was cut at once, not just those past the cap";
  served = false;
  for (int i = 0; i < 300 && !served; ++i) {
    pub.send("pose/a", {payload, 1});
    served = receiver.receive(m, 10ms);
  }
  EXPECT_TRUE(served) << "the handshaken receiver lost its place";
  EXPECT_EQ(resubscribed + pub.take_new_subscriptions(), 0) << "the established receiver's connection was cut for the newcomers";
  // Those never handshaken are gone once their handshake time is up.
  std::this_thread::sleep_for(std::chrono::milliseconds(handshake_timeout_ms + 500));
  int open = 0;
  for (const int fd : idle) open += closed_by_peer(fd, 1ms) ? 0 : 1;
  EXPECT_EQ(open, 0) << "idle connections outlived the handshake timeout";
  for (const int fd : idle) ::close(fd);
}
