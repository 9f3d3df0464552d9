// usolver-live's QTM RT client against usolver's QTM server on loopback, and the packets both
// speak: framing across TCP reads, 3D components, the labels' XML, a restart and changed labels.
#include "usolver/capture/qtm_client.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "usolver/capture/qtm_packet.hpp"
#include "usolver/capture/qtm_server.hpp"
#include "usolver/core/clock.hpp"

using namespace usolver;
using namespace std::chrono_literals;

namespace {

void pump(CaptureSource& client, QtmServer* server, std::vector<MarkerFrame>& out, const std::function<bool()>& done,
          std::chrono::milliseconds limit = 5000ms) {
  const auto deadline = monotonic_ns() + static_cast<std::uint64_t>(limit.count()) * 1'000'000;
  while (!done() && monotonic_ns() < deadline) {
    client.poll(out, 5ms);
    if (server) server->serve(0ms);
  }
}

std::vector<std::array<float, 3>> markers(std::uint32_t n, std::size_t count) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<std::array<float, 3>> m;
  for (std::size_t k = 0; k < count; ++k)
    m.push_back(k == 0 && n % 4 == 0 ? std::array<float, 3>{nan, nan, nan} : std::array<float, 3>{10.f * k, 20.f + n, 1500.f});
  return m;
}

}  // namespace

TEST(QtmPacket, PacketsSurviveBeingCutAnywhereInTheStream) {
  std::vector<std::uint8_t> stream;
  for (const auto& p : {encode_qtm(QtmType::command, "QTM RT Interface connected"), encode_qtm(QtmType::xml, "<x/>"),
                        encode_qtm_frame({123, 7, true, true, 1, 2, {{1, 2, 3}, {4, 5, 6}}, {0.5f, -1.f}})})
    stream.insert(stream.end(), p.begin(), p.end());
  for (std::size_t chunk = 1; chunk <= stream.size(); chunk += 7) {
    QtmStream s;
    std::vector<QtmPacket> got;
    for (std::size_t at = 0; at < stream.size(); at += chunk) {
      s.feed(stream.data() + at, std::min(chunk, stream.size() - at));
      for (QtmPacket p; s.next(p);) got.push_back(p);
    }
    ASSERT_EQ(got.size(), 3u) << chunk;
    EXPECT_EQ(got[0].text(), "QTM RT Interface connected");
    EXPECT_EQ(got[1].type, QtmType::xml);
    QtmFrame f;
    ASSERT_EQ(decode_qtm_frame(got[2].body.data(), got[2].body.size(), f), "");
    EXPECT_EQ(f.frame, 7u);
    EXPECT_EQ(f.timestamp_us, 123u);
    EXPECT_TRUE(f.residuals);
    EXPECT_EQ(f.markers[1][2], 6.f);
    EXPECT_EQ(f.residual[1], -1.f);
  }
  QtmStream bad;
  const std::uint8_t tiny[] = {3, 0, 0, 0, 1, 0, 0, 0};
  bad.feed(tiny, sizeof tiny);
  QtmPacket p;
  EXPECT_FALSE(bad.next(p));
  EXPECT_NE(bad.error().find("at least 8"), std::string::npos);
}

TEST(QtmPacket, ABrokenComponentIsAnError) {
  auto packet = encode_qtm_frame({0, 1, true, false, 0, 0, {{1, 2, 3}}, {}});
  QtmFrame f;
  std::vector<std::uint8_t> body(packet.begin() + 8, packet.end());
  body[16 + 8] = 9;  // the component says 9 markers
  EXPECT_NE(decode_qtm_frame(body.data(), body.size(), f).find("cannot hold"), std::string::npos);
  body.resize(body.size() - 5);
  EXPECT_NE(decode_qtm_frame(body.data(), body.size(), f), "");
}

TEST(QtmPacket, LabelsRoundTripThroughTheParametersXml) {
  const std::vector<std::string> labels{"Actor:LFHD", "Actor:R&D", "Prop<1>"};
  std::string error;
  EXPECT_EQ(qtm_labels(qtm_parameters_xml(labels, 120, true, true), error), labels);
  EXPECT_EQ(error, "");
  qtm_labels("<QTM_Parameters_Ver_1.19><General/></QTM_Parameters_Ver_1.19>", error);
  EXPECT_NE(error.find("no <The_3D>"), std::string::npos);
}

TEST(QtmClient, StreamsUsolversServerGroupingLabelsBySubject) {
  QtmServer server({"127.0.0.1", 0});
  server.set_labels({"Actor:LFHD", "Actor:RFHD", "Actor:LBHD", "Prop:A", "Loose"}, 100);
  const std::string url = "qtm://127.0.0.1:" + std::to_string(server.port());
  QtmClient client(url, parse_qtm_url(url, {"stage"}));
  std::vector<MarkerFrame> out;
  pump(client, &server, out, [&] { return server.streaming_clients() == 1; });
  ASSERT_EQ(server.streaming_clients(), 1u);
  for (std::uint32_t n = 1; n <= 40; ++n) server.send_frame(n, n * 10'000, markers(n, 5));
  pump(client, &server, out, [&] { return out.size() >= 120; });
  ASSERT_EQ(out.size(), 120u);  // three subjects a frame
  EXPECT_EQ(out[0].subject, "Actor");
  EXPECT_EQ(out[0].names, (std::vector<std::string>{"Actor:LFHD", "Actor:RFHD", "Actor:LBHD"}));
  EXPECT_EQ(out[1].subject, "Prop");
  EXPECT_EQ(out[2].subject, "stage");  // no prefix: --subject
  EXPECT_EQ(out[2].names, (std::vector<std::string>{"Loose"}));
  EXPECT_FLOAT_EQ(out[0].frame_rate_hz, 100.f);
  for (std::size_t i = 0; i < out.size(); i += 3) {
    const auto n = static_cast<std::int64_t>(i / 3 + 1);
    ASSERT_EQ(out[i].frame_number, n);
    EXPECT_EQ(out[i].validity[0], n % 4 == 0 ? MarkerValidity::missing : MarkerValidity::valid);
    EXPECT_FLOAT_EQ(out[i].positions_mm[1].y, 20.f + n);
    EXPECT_FLOAT_EQ(out[i + 1].positions_mm[0].x, 30.f);
  }
  EXPECT_EQ(client.counters().malformed, 0u);
  EXPECT_EQ(client.state(), CaptureState::streaming);
}

TEST(QtmClient, ReconnectsAfterARestartAndTakesNewLabels) {
  auto server = std::make_unique<QtmServer>(QtmServerOptions{"127.0.0.1", 0});
  const auto port = server->port();
  server->set_labels({"A:X", "A:Y"}, 120);
  const std::string url = "qtm://127.0.0.1:" + std::to_string(port);
  QtmClient client(url, parse_qtm_url(url));
  std::vector<MarkerFrame> out;
  pump(client, server.get(), out, [&] { return server->streaming_clients() == 1; });
  server->send_frame(1, 0, markers(1, 2));
  pump(client, server.get(), out, [&] { return out.size() == 1; });
  ASSERT_EQ(out.size(), 1u);
  server.reset();  // QTM goes away
  server = std::make_unique<QtmServer>(QtmServerOptions{"127.0.0.1", port});
  server->set_labels({"B:X", "B:Y", "B:Z"}, 120);
  pump(client, server.get(), out, [&] { return server->streaming_clients() == 1; }, 6000ms);
  ASSERT_EQ(server->streaming_clients(), 1u);
  EXPECT_EQ(client.counters().reconnects, 1u);
  out.clear();
  server->send_frame(1, 0, markers(1, 3));  // frame numbers start again
  pump(client, server.get(), out, [&] { return out.size() == 1; });
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].subject, "B");
  EXPECT_EQ(out[0].names.size(), 3u);
  EXPECT_EQ(client.counters().model_changes, 2u);
  // A frame whose marker count no longer matches the labels is held back and the labels asked for again.
  server->set_labels({"B:X", "B:Y", "B:Z", "B:W"}, 120);
  for (std::uint32_t n = 2; n < 100 && client.counters().model_changes < 3; ++n) {
    server->send_frame(n, 0, markers(n, 4));
    pump(client, server.get(), out, [] { return false; }, 20ms);
  }
  EXPECT_EQ(client.counters().model_changes, 3u);
  EXPECT_GE(client.counters().without_names, 1u);
}
