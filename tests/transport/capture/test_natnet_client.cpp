// usolver-live's NatNet client against usolver's NatNet server and against a real Motive 2.1
// session's packets, all on loopback: names from the model definition, occlusion, units and axes,
// keep-alive, a server restart, a changed model, and bad, lost and late packets.
#include "usolver/capture/natnet_client.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <thread>

#include "test_paths.hpp"
#include "usolver/capture/natnet_server.hpp"
#include "usolver/capture/natnet_subjects.hpp"
#include "usolver/capture/packet_capture.hpp"
#include "usolver/core/clock.hpp"

using namespace usolver;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// Polls the client, serving the server between polls, until `done` or 5 s (bounded).
void pump(CaptureSource& client, std::vector<MarkerFrame>& out, const std::function<bool()>& done,
          NatNetServer* server = nullptr, std::chrono::milliseconds limit = 5000ms) {
  const auto deadline = monotonic_ns() + static_cast<std::uint64_t>(limit.count()) * 1'000'000;
  while (!done() && monotonic_ns() < deadline) {
    client.poll(out, 5ms);
    if (server) server->serve(0ms);
  }
}

MarkerFrame subject_frame(const std::string& subject, std::int64_t n, std::size_t markers) {
  MarkerFrame f;
  f.subject = subject;
  f.frame_number = n;
  for (std::size_t k = 0; k < markers; ++k) {
    f.names.push_back("M" + std::to_string(k));
    f.positions_mm.push_back({100.f * k + n, 200.f + n, 1000.f + k});
    f.validity.push_back(k == 1 && n % 5 == 0 ? MarkerValidity::missing : MarkerValidity::valid);
  }
  return f;
}

std::vector<std::string> names_of(std::size_t n, const char* prefix = "M") {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(prefix + std::to_string(k));
  return out;
}

std::string url(std::uint16_t port, const std::string& query = "") {
  return "natnet://127.0.0.1:" + std::to_string(port) + "?data_port=0" + query;
}

}  // namespace

TEST(NatNetSubjects, MotivesYUpMetresBecomeZUpMillimetres) {
  const auto p = natnet_to_world_mm({1.f, 2.f, 3.f}, NatNetUp::y);
  EXPECT_FLOAT_EQ(p.x, 1000.f);
  EXPECT_FLOAT_EQ(p.y, -3000.f);
  EXPECT_FLOAT_EQ(p.z, 2000.f);  // Motive's up is usolver's up
  const auto back = world_mm_to_natnet(p, NatNetUp::y);
  EXPECT_FLOAT_EQ(back[0], 1.f);
  EXPECT_FLOAT_EQ(back[1], 2.f);
  EXPECT_FLOAT_EQ(back[2], 3.f);
  EXPECT_FLOAT_EQ(natnet_to_world_mm({1.f, 2.f, 3.f}, NatNetUp::z).y, 2000.f);
}

TEST(NatNetSubjects, OccludedAndUnseenMarkersAreMissingNeverZeros) {
  NatNetModelDef m;
  m.marker_sets = {{"Tree", {"A", "B", "C"}}, {"all", {"Tree_A", "Tree_B", "Tree_C"}}};
  m.rigid_bodies = {{"Tree", 7, -1, {}, {}, {}, {}}};
  NatNetFrame f;
  f.frame = 10;
  f.marker_sets = {{"Tree", {{0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f}, {0.7f, 0.8f, 0.9f}}}};
  f.labeled = {{7, 2, {0.4f, 0.5f, 0.6f}, 0.01f, 0x01 | 0x02, 0}, {7, 3, {0.7f, 0.8f, 0.9f}, 0.01f, 0x02, 0}};  // A unseen, B occluded
  std::vector<MarkerFrame> out;
  NatNetSubjects(m).to_marker_frames(f, NatNetUp::y, 99, 120.f, out);
  ASSERT_EQ(out.size(), 1u);  // "all" is no subject
  EXPECT_EQ(out[0].subject, "Tree");
  EXPECT_EQ(out[0].names, (std::vector<std::string>{"A", "B", "C"}));
  EXPECT_EQ(out[0].validity, (std::vector<MarkerValidity>{MarkerValidity::missing, MarkerValidity::missing, MarkerValidity::valid}));
  EXPECT_FLOAT_EQ(out[0].positions_mm[2].z, 800.f);
  EXPECT_EQ(out[0].frame_number, 10);
  EXPECT_EQ(out[0].capture_time_ns, 99u);
  // Without labeled markers of its asset, a marker set's zeros are what marks a missing marker.
  f.labeled.clear();
  f.marker_sets[0].markers[0] = {0, 0, 0};
  out.clear();
  NatNetSubjects(m).to_marker_frames(f, NatNetUp::y, 99, 120.f, out);
  EXPECT_EQ(out.at(0).validity, (std::vector<MarkerValidity>{MarkerValidity::missing, MarkerValidity::valid, MarkerValidity::valid}));
}

TEST(NatNetClient, ReadsUsolversServerOnLoopbackInEveryBitstream) {
  for (const std::string version : {"", "&version=3.0", "&version=4.0"}) {
    SCOPED_TRACE(version);
    NatNetServer server({"127.0.0.1", 0});
    server.set_subjects({{"Actor", names_of(3)}, {"Prop", names_of(2)}});
    NatNetClient client(url(server.port(), version), parse_natnet_url(url(server.port(), version)));
    std::vector<MarkerFrame> out;
    pump(client, out, [&] { return client.counters().model_changes > 0 && server.clients() == 1; }, &server);
    ASSERT_EQ(server.clients(), 1u);
    std::this_thread::sleep_for(20ms);  // the bitstream answer
    pump(client, out, [] { return false; }, &server, 50ms);
    for (std::int64_t n = 1; n <= 50; ++n) {
      server.send_frame({subject_frame("Actor", n, 3), subject_frame("Prop", n, 2)}, static_cast<double>(n) / 120.0);
      client.poll(out, 0ms);
    }
    pump(client, out, [&] { return out.size() >= 100; }, &server);
    ASSERT_EQ(out.size(), 100u);
    EXPECT_EQ(client.counters().malformed, 0u);
    EXPECT_EQ(client.state(), CaptureState::streaming);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const auto& f = out[i];
      const auto n = static_cast<std::int64_t>(i / 2 + 1);
      const auto want = subject_frame(i % 2 ? "Prop" : "Actor", n, i % 2 ? 2 : 3);
      ASSERT_EQ(f.subject, want.subject);
      ASSERT_EQ(f.frame_number, n);
      ASSERT_EQ(f.names, want.names);
      ASSERT_EQ(f.validity, want.validity) << n;
      for (std::size_t k = 0; k < f.names.size(); ++k)
        if (want.validity[k] == MarkerValidity::valid) {
          ASSERT_NEAR(f.positions_mm[k].x, want.positions_mm[k].x, 1e-3);
          ASSERT_NEAR(f.positions_mm[k].y, want.positions_mm[k].y, 1e-3);
          ASSERT_NEAR(f.positions_mm[k].z, want.positions_mm[k].z, 1e-3);
        }
      EXPECT_GT(f.capture_time_ns, 0u);
    }
    EXPECT_NEAR(out.back().frame_rate_hz, 120.f, 0.5f);  // from Motive's own clock
  }
}

TEST(NatNetClient, FollowsAServerRestartAndAChangedModel) {
  std::vector<MarkerFrame> out;
  std::uint16_t port = 0;
  auto server = std::make_unique<NatNetServer>(NatNetServerOptions{"127.0.0.1", 0});
  port = server->port();
  server->set_subjects({{"Actor", names_of(3)}});
  NatNetClient client(url(port), parse_natnet_url(url(port)));
  pump(client, out, [&] { return client.counters().model_changes == 1 && server->clients() == 1; }, server.get());
  server->send_frame({subject_frame("Actor", 1, 3)}, 0.0);
  pump(client, out, [&] { return out.size() == 1; }, server.get());
  ASSERT_EQ(out.size(), 1u);

  server.reset();  // Motive stops
  pump(client, out, [&] { return client.state() == CaptureState::silent; }, nullptr, 3000ms);
  EXPECT_EQ(client.state(), CaptureState::silent);
  server = std::make_unique<NatNetServer>(NatNetServerOptions{"127.0.0.1", port});  // ... and comes back with another actor
  server->set_subjects({{"Dancer", names_of(4)}});
  pump(client, out, [&] { return client.counters().reconnects == 1 && client.counters().model_changes == 2; }, server.get(), 4000ms);
  EXPECT_EQ(client.counters().reconnects, 1u);
  out.clear();
  server->send_frame({subject_frame("Dancer", 1, 4)}, 0.0);  // frame numbers start again
  pump(client, out, [&] { return out.size() == 1; }, server.get());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].subject, "Dancer");
  EXPECT_EQ(out[0].names.size(), 4u);

  // A new marker set while streaming: frames say "models changed", the client asks again.
  server->set_subjects({{"Dancer", names_of(4, "N")}});
  out.clear();
  const auto deadline = monotonic_ns() + 3'000'000'000ull;
  for (std::int64_t n = 2; monotonic_ns() < deadline && client.counters().model_changes < 3; ++n) {
    server->send_frame({subject_frame("Dancer", n, 4)}, n / 120.0);
    client.poll(out, 5ms);
    server->serve(0ms);
  }
  EXPECT_EQ(client.counters().model_changes, 3u);
  out.clear();
  server->send_frame({subject_frame("Dancer", 500, 4)}, 4.0);
  pump(client, out, [&] { return !out.empty(); }, server.get());
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.back().names.front(), "N0");
}

// The test plays Motive with a real Motive 2.1 session's packets: it answers the client's CONNECT
// and REQUEST_MODELDEF with the recorded SERVERINFO and MODELDEF, then sends frames. Nothing goes
// to the recorded addresses: every packet goes to the client on 127.0.0.1, or to a multicast group
// on the loopback interface with TTL 0, so it never leaves this host.
class RecordedMotive {
 public:
  static fs::path dir() { return test::shared_dir() / "data/natnet/motive-2.1"; }

  RecordedMotive() {
    for (const auto& d : read_packet_capture((dir() / "traffic.pcapng").string()).datagrams) {
      if (d.payload.empty()) continue;
      if (d.payload[0] == 1) server_info_ = d.payload;
      if (d.payload[0] == 5) modeldef_ = d.payload;
      if (d.payload[0] == 7) frames.push_back(d.payload);
    }
    socket_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bound_ = ::bind(socket_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    socklen_t len = sizeof a;
    ::getsockname(socket_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~RecordedMotive() { ::close(socket_); }
  RecordedMotive(const RecordedMotive&) = delete;
  RecordedMotive& operator=(const RecordedMotive&) = delete;

  bool bound() const { return bound_; }
  std::uint16_t port() const { return port_; }  ///< the command port the client connects to

  /// Answers CONNECT with SERVERINFO and REQUEST_MODELDEF with MODELDEF, polling the client
  /// meanwhile; false when the client did not ask within about 2 s each.
  bool connect(CaptureSource& client, std::vector<MarkerFrame>& out) {
    return answer(client, out, 0, server_info_) && answer(client, out, 4, modeldef_);
  }
  /// To the client's command socket.
  void send(const std::vector<std::uint8_t>& m) {
    ::sendto(socket_, m.data(), m.size(), 0, reinterpret_cast<sockaddr*>(&peer_), sizeof peer_);
  }
  /// To `group`:`port` on the loopback interface, TTL 0; false when the kernel refused it.
  bool send_to_group(const std::vector<std::uint8_t>& m, const char* group, std::uint16_t port) {
    in_addr loopback{htonl(INADDR_LOOPBACK)};
    const unsigned char ttl = 0, loop = 1;
    ::setsockopt(socket_, IPPROTO_IP, IP_MULTICAST_IF, &loopback, sizeof loopback);
    ::setsockopt(socket_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
    ::setsockopt(socket_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
    sockaddr_in g{};
    g.sin_family = AF_INET;
    g.sin_port = htons(port);
    ::inet_pton(AF_INET, group, &g.sin_addr);
    return ::sendto(socket_, m.data(), m.size(), 0, reinterpret_cast<sockaddr*>(&g), sizeof g) == static_cast<ssize_t>(m.size());
  }

  std::vector<std::vector<std::uint8_t>> frames;  ///< the session's 518 FRAMEOFDATA messages

 private:
  bool answer(CaptureSource& client, std::vector<MarkerFrame>& out, int want_id, const std::vector<std::uint8_t>& reply) {
    for (int k = 0; k < 100; ++k) {  // bounded in count and time
      client.poll(out, 10ms);
      std::uint8_t b[1024];
      pollfd p{socket_, POLLIN, 0};
      if (::poll(&p, 1, 10) <= 0) continue;
      socklen_t l = sizeof peer_;
      if (::recvfrom(socket_, b, sizeof b, 0, reinterpret_cast<sockaddr*>(&peer_), &l) >= 4 && b[0] == want_id) {
        send(reply);
        return true;
      }
    }
    return false;
  }
  std::vector<std::uint8_t> server_info_, modeldef_;
  int socket_ = -1;
  bool bound_ = false;
  std::uint16_t port_ = 0;
  sockaddr_in peer_{};
};

// The 518 recorded frames, with bad, late and lost ones among them, unicast.
TEST(NatNetClient, ReadsARealMotiveSessionReplayedOnLoopback) {
  if (!fs::exists(RecordedMotive::dir())) GTEST_SKIP() << "needs ../shared/data/natnet/motive-2.1 (not present)";
  RecordedMotive motive;
  const auto& frames = motive.frames;
  ASSERT_EQ(frames.size(), 518u);
  ASSERT_TRUE(motive.bound());
  const auto u = url(motive.port());
  NatNetClient client(u, parse_natnet_url(u));
  std::vector<MarkerFrame> out;
  ASSERT_TRUE(motive.connect(client, out));
  pump(client, out, [&] { return client.counters().model_changes == 1; });
  ASSERT_EQ(client.counters().model_changes, 1u);
  const auto sending_ns = wall_clock_ns();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (i == 100) continue;                                                  // lost
    motive.send(frames[i]);
    if (i == 200) motive.send(frames[150]);                                  // late
    if (i == 300) motive.send({frames[i].begin(), frames[i].begin() + 40});  // cut off
    if (i == 301) motive.send({0x07, 0x00, 0x02, 0x00, 0xff, 0xff});         // nonsense
    if (i % 64 == 0) client.poll(out, 1ms);
  }
  pump(client, out, [&] { return out.size() >= 517; });
  ASSERT_EQ(out.size(), 517u);
  const auto c = client.counters();
  EXPECT_EQ(c.lost, 1u);
  EXPECT_EQ(c.out_of_order, 1u);
  EXPECT_EQ(c.malformed, 2u);
  EXPECT_EQ(c.frames, 518u);
  // RaceQuad's 5 markers, named by its marker set, placed by its labeled markers (model id 2).
  NatNetMessage first;
  decode_natnet(frames[0].data(), frames[0].size(), {3, 0}, first);
  const auto& labeled = std::get<NatNetFrame>(first).labeled;
  EXPECT_EQ(out[0].subject, "RaceQuad");
  EXPECT_EQ(out[0].names, (std::vector<std::string>{"Marker1", "Marker2", "Marker3", "Marker4", "Marker5"}));
  EXPECT_EQ(out[0].frame_number, 162734);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(out[0].validity[k], MarkerValidity::valid);
    EXPECT_NEAR(out[0].positions_mm[k].z, labeled[k].pos[1] * 1000.f, 1e-3);   // Motive's Y up
    EXPECT_NEAR(out[0].positions_mm[k].y, -labeled[k].pos[2] * 1000.f, 1e-3);
  }
  EXPECT_NEAR(out.back().frame_rate_hz, 120.f, 1.f);  // the session ran at 120 Hz
  // Motive's clock (3,312,787 Hz) says 18,204 ticks, 5.5 ms, passed from mid-exposure to transmit:
  // the capture time is that much before the frame arrived here.
  EXPECT_GT(out[0].capture_time_ns + 5'600'000, sending_ns);
  EXPECT_LT(out[0].capture_time_ns + 5'400'000, wall_clock_ns());
}

// Multicast, as Motive streams by default: 120 recorded frames go to 239.255.42.99, the command
// channel stays unicast.
TEST(NatNetClient, ReadsRecordedFramesFromAMulticastGroupOnLoopback) {
  if (!fs::exists(RecordedMotive::dir())) GTEST_SKIP() << "needs ../shared/data/natnet/motive-2.1 (not present)";
  RecordedMotive motive;
  ASSERT_TRUE(motive.bound());
  const std::vector<std::vector<std::uint8_t>> frames(motive.frames.begin(), motive.frames.begin() + 120);
  const auto data_port = static_cast<std::uint16_t>(motive.port() + 1);
  const std::string u = "natnet://127.0.0.1:" + std::to_string(motive.port()) + "?multicast=239.255.42.99&local=127.0.0.1&data_port=" +
                        std::to_string(data_port);
  NatNetClient client(u, parse_natnet_url(u));
  std::vector<MarkerFrame> out;
  ASSERT_TRUE(motive.connect(client, out));
  pump(client, out, [&] { return client.counters().model_changes == 1; });
  for (const auto& f : frames) {
    ASSERT_TRUE(motive.send_to_group(f, "239.255.42.99", data_port));
    client.poll(out, 0ms);
  }
  pump(client, out, [&] { return out.size() >= frames.size(); });
  ASSERT_EQ(out.size(), frames.size());
  EXPECT_EQ(out[0].subject, "RaceQuad");
  EXPECT_EQ(client.counters().malformed, 0u);
  EXPECT_EQ(client.counters().lost, 0u);
}

TEST(NatNetClient, ABadUrlSaysWhatIsWrong) {
  EXPECT_THROW(parse_natnet_url("natnet://"), std::exception);
  try {
    parse_natnet_url("natnet://127.0.0.1?up=x");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("up= takes y or z"), std::string::npos) << e.what();
  }
  try {
    parse_natnet_url("natnet://127.0.0.1?colour=red");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("unknown query key 'colour'"), std::string::npos) << e.what();
  }
  const auto o = parse_natnet_url("natnet://10.0.0.5:1600?multicast=239.255.42.99&local=10.0.0.2&up=z&version=4.1");
  EXPECT_EQ(o.host, "10.0.0.5");
  EXPECT_EQ(o.command_port, 1600);
  EXPECT_EQ(o.multicast, "239.255.42.99");
  EXPECT_EQ(o.up, NatNetUp::z);
  EXPECT_TRUE(o.version && o.version->major == 4 && o.version->minor == 1);
}
