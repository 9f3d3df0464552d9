// The NatNet decoder on a real Motive 2.1 (NatNet 3.0) session and its single packets
// (../shared/data/natnet/motive-2.1), and the encoder's 3.0, 4.0 and 4.1 framing.
#include "usolver/capture/natnet_message.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "test_paths.hpp"
#include "usolver/capture/packet_capture.hpp"

using namespace usolver;
namespace fs = std::filesystem;

namespace {

fs::path motive_dir() { return test::shared_dir() / "data/natnet/motive-2.1"; }

std::vector<std::uint8_t> packet(const std::string& name) {
  std::ifstream in(motive_dir() / name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename T>
T decoded(const std::vector<std::uint8_t>& bytes, NatNetVersion v = {3, 0}) {
  NatNetMessage m;
  const auto r = decode_natnet(bytes.data(), bytes.size(), v, m);
  EXPECT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.consumed, bytes.size());
  return std::holds_alternative<T>(m) ? std::get<T>(m) : T{};
}

#define NEED_MOTIVE_DATA() \
  if (!fs::exists(motive_dir())) GTEST_SKIP() << "needs ../shared/data/natnet/motive-2.1 (not present)"

NatNetFrame sample_frame() {
  NatNetFrame f;
  f.frame = 4242;
  f.marker_sets = {{"Actor", {{0.1f, 1.2f, -0.3f}, {0, 0, 0}}}, {"all", {{0.1f, 1.2f, -0.3f}}}};
  f.unlabeled = {{1, 2, 3}};
  f.rigid_bodies = {{2, {0.5f, 1.5f, 0.25f}, {0, 0.7071f, 0, 0.7071f}, 0.0005f, true}};
  f.skeletons = {{7, {{(7 << 16) | 1, {1, 1, 1}, {0, 0, 0, 1}, 0.001f, true}}}};
  f.labeled = {{1, 1, {0.1f, 1.2f, -0.3f}, 0.014f, 0x0a, 0.0002f}};
  f.force_plates = {{3, {{1.f, 2.f}, {3.f}}}};
  f.timecode = 0x01020304;
  f.timecode_subframe = 1;
  f.timestamp_s = 12.5;
  f.mid_exposure_ticks = 100, f.data_received_ticks = 200, f.transmit_ticks = 300;
  f.params = 0x02;
  return f;
}

}  // namespace

TEST(NatNetMessage, DecodesMotivesFramePacketToItsLastByte) {
  NEED_MOTIVE_DATA();
  const auto f = decoded<NatNetFrame>(packet("mocapframe_packet_v3.bin"));
  EXPECT_EQ(f.frame, 162734);
  EXPECT_TRUE(f.marker_sets.empty());
  ASSERT_EQ(f.unlabeled.size(), 5u);
  EXPECT_NEAR(f.unlabeled[0][0], 0.1272162, 1e-6);
  EXPECT_NEAR(f.unlabeled[4][2], -0.7529538, 1e-6);
  ASSERT_EQ(f.rigid_bodies.size(), 1u);
  EXPECT_EQ(f.rigid_bodies[0].id, 2);
  EXPECT_NEAR(f.rigid_bodies[0].pos[1], 1.4471314, 1e-6);
  EXPECT_NEAR(f.rigid_bodies[0].quat[3], -0.8573577, 1e-6);
  EXPECT_NEAR(f.rigid_bodies[0].error, 0.0005152203, 1e-9);
  EXPECT_TRUE(f.rigid_bodies[0].valid);
  ASSERT_EQ(f.labeled.size(), 6u);
  EXPECT_EQ(f.labeled[0].model_id, 2);
  EXPECT_EQ(f.labeled[0].marker_id, 1);
  EXPECT_TRUE(f.labeled[0].pc_solved());
  EXPECT_FALSE(f.labeled[0].occluded());
  EXPECT_EQ(f.labeled[5].model_id, 0);
  EXPECT_EQ(f.labeled[5].marker_id, 50007);
  EXPECT_NEAR(f.timestamp_s, 1356.117, 1e-3);
  EXPECT_EQ(f.mid_exposure_ticks, 1416497730518u);
  EXPECT_EQ(f.transmit_ticks, 1416497748722u);
  EXPECT_FALSE(f.models_changed());
}

TEST(NatNetMessage, AnOccludedMarkerIsMissingFromTheLabeledMarkers) {
  NEED_MOTIVE_DATA();
  const auto f = decoded<NatNetFrame>(packet("mocapframe_packet_occluded_v3.bin"));
  ASSERT_EQ(f.marker_sets.size(), 2u);
  EXPECT_EQ(f.marker_sets[0].name, "FakeTree");
  EXPECT_EQ(f.marker_sets[0].markers.size(), 5u);
  ASSERT_EQ(f.labeled.size(), 4u);  // marker 1 of 5 is not there
  EXPECT_EQ(f.labeled[0].marker_id, 2);
  EXPECT_TRUE(f.labeled[0].occluded());
}

TEST(NatNetMessage, DecodesTheModelDefinitionServerInfoAndCommands) {
  NEED_MOTIVE_DATA();
  const auto m = decoded<NatNetModelDef>(packet("modeldef_packet_v3.bin"));
  ASSERT_EQ(m.rigid_bodies.size(), 1u);
  EXPECT_EQ(m.rigid_bodies[0].name, "RaceQuad");
  EXPECT_EQ(m.rigid_bodies[0].id, 2);
  EXPECT_EQ(m.rigid_bodies[0].parent, -1);
  ASSERT_EQ(m.rigid_bodies[0].markers.size(), 5u);
  EXPECT_NEAR(m.rigid_bodies[0].markers[0][0], 0.16115899, 1e-6);
  ASSERT_EQ(m.marker_sets.size(), 2u);
  EXPECT_EQ(m.marker_sets[0].name, "RaceQuad");
  EXPECT_EQ(m.marker_sets[0].markers, (std::vector<std::string>{"Marker1", "Marker2", "Marker3", "Marker4", "Marker5"}));
  EXPECT_EQ(m.marker_sets[1].name, "all");
  EXPECT_EQ(m.marker_sets[1].markers.back(), "RaceQuad_5");

  const auto s = decoded<NatNetServerInfo>(packet("serverinfo_packet_v3.bin"));
  EXPECT_EQ(s.application, "Motive");
  EXPECT_EQ(s.app_version, (std::array<std::uint8_t, 4>{2, 1, 0, 0}));
  EXPECT_EQ(s.natnet_version, (std::array<std::uint8_t, 4>{3, 0, 0, 0}));
  EXPECT_EQ(s.data_port, 1511);
  EXPECT_TRUE(s.multicast);
  EXPECT_EQ(to_string(s.multicast_group), "239.255.42.99");

  const auto c = decoded<NatNetConnect>(packet("connect_packet_v3.bin"));
  EXPECT_EQ(c.client, "NatNetLib");
  EXPECT_EQ(c.version, (std::array<std::uint8_t, 4>{3, 0, 0, 0}));
  EXPECT_EQ(decoded<NatNetConnect>(packet("discovery_packet_v3.bin")).client, "NatNetLib");
  EXPECT_EQ(decoded<NatNetOther>(packet("requestmodeldef_packet_v3.bin")).id, NatNetId::request_modeldef);
  EXPECT_EQ(decoded<NatNetOther>(packet("echorequest_packet_v3.bin")).id, NatNetId::echo_request);
  EXPECT_EQ(decoded<NatNetOther>(packet("echoresponse_packet_v3.bin")).payload.size(), 16u);
}

TEST(NatNetMessage, DecodesEveryPacketOfARealMotiveSession) {
  NEED_MOTIVE_DATA();
  const auto capture = read_packet_capture((motive_dir() / "traffic.pcapng").string());
  EXPECT_EQ(capture.packets, capture.datagrams.size());
  std::vector<std::int32_t> frames;
  int modeldefs = 0;
  for (const auto& d : capture.datagrams) {
    NatNetMessage m;
    const auto r = decode_natnet(d.payload.data(), d.payload.size(), {3, 0}, m);
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_EQ(r.consumed, d.payload.size());
    if (const auto* f = std::get_if<NatNetFrame>(&m)) {
      EXPECT_EQ(d.dst_port, 1511);
      ASSERT_EQ(f->rigid_bodies.size(), 1u);
      EXPECT_EQ(f->rigid_bodies[0].id, 2);
      frames.push_back(f->frame);
    }
    if (const auto* md = std::get_if<NatNetModelDef>(&m)) {
      ++modeldefs;
      ASSERT_EQ(md->marker_sets.size(), 2u);
      EXPECT_EQ(md->marker_sets[0].name, "RaceQuad");
    }
  }
  ASSERT_EQ(frames.size(), 518u);
  for (std::size_t i = 1; i < frames.size(); ++i) ASSERT_EQ(frames[i], frames[i - 1] + 1) << i;
  EXPECT_EQ(modeldefs, 1);
}

TEST(NatNetMessage, EmptyFramesHaveTheDocumentedSizes) {
  // 78 payload bytes in NatNet 3.0-4.0; 4.1 adds a size after each of 8 section counts (one
  // more section, assets) and the precision timestamp: 122 (OptiTrack's documentation).
  EXPECT_EQ(encode_natnet(NatNetFrame{}, {3, 0}).size() - 4, 78u);
  EXPECT_EQ(encode_natnet(NatNetFrame{}, {4, 0}).size() - 4, 78u);
  EXPECT_EQ(encode_natnet(NatNetFrame{}, {4, 1}).size() - 4, 122u);
}

TEST(NatNetMessage, FramesAndModelsRoundTripInEveryBitstream) {
  for (const NatNetVersion v : {NatNetVersion{3, 0}, NatNetVersion{3, 1}, NatNetVersion{4, 0}, NatNetVersion{4, 1}, NatNetVersion{4, 2}}) {
    SCOPED_TRACE(std::to_string(v.major) + "." + std::to_string(v.minor));
    const auto f = sample_frame();
    const auto back = decoded<NatNetFrame>(encode_natnet(f, v), v);
    EXPECT_EQ(back.frame, f.frame);
    ASSERT_EQ(back.marker_sets.size(), 2u);
    EXPECT_EQ(back.marker_sets[0].markers[0], f.marker_sets[0].markers[0]);
    EXPECT_EQ(back.skeletons.at(0).bones.at(0).id, (7 << 16) | 1);
    EXPECT_EQ(back.labeled.at(0).params, 0x0a);
    EXPECT_EQ(back.force_plates.at(0).channels.at(0), (std::vector<float>{1.f, 2.f}));
    EXPECT_EQ(back.timecode, f.timecode);
    EXPECT_EQ(back.timestamp_s, 12.5);
    EXPECT_EQ(back.transmit_ticks, 300u);
    EXPECT_TRUE(back.models_changed());

    NatNetModelDef m;
    m.marker_sets = {{"Actor", {"LFHD", "RFHD"}}};
    m.rigid_bodies = {{"Actor", 1, -1, {0, 0, 0}, {{0, 0, 0}, {0.1f, 0, 0}}, {0, 0}, {"LFHD", "RFHD"}}};
    m.skeletons = {{"Body", 3, {{"Body_Hip", 1, -1, {0, 1, 0}, {}, {}, {}}}}};
    const auto mb = decoded<NatNetModelDef>(encode_natnet(m, v), v);
    EXPECT_EQ(mb.marker_sets.at(0).markers, m.marker_sets[0].markers);
    EXPECT_EQ(mb.rigid_bodies.at(0).markers.size(), 2u);
    if (v.major >= 4) {
      EXPECT_EQ(mb.rigid_bodies.at(0).marker_names, m.rigid_bodies[0].marker_names);
    }
    EXPECT_EQ(mb.skeletons.at(0).bones.at(0).name, "Body_Hip");
  }
}

TEST(NatNetMessage, EveryCutOrCorruptPacketIsAnErrorNotACrash) {
  for (const NatNetVersion v : {NatNetVersion{3, 0}, NatNetVersion{4, 1}}) {
    const auto bytes = encode_natnet(sample_frame(), v);
    NatNetMessage m;
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      auto cut = std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
      EXPECT_FALSE(decode_natnet(cut.data(), cut.size(), v, m).ok()) << n;  // the header's size no longer matches
      if (n >= 4) {  // ... nor does a header patched to match the cut
        cut[2] = static_cast<std::uint8_t>(n - 4), cut[3] = static_cast<std::uint8_t>((n - 4) >> 8);
        EXPECT_FALSE(decode_natnet(cut.data(), cut.size(), v, m).ok()) << n;
      }
    }
    auto huge = bytes;
    huge[8] = 0xff, huge[9] = 0xff, huge[10] = 0xff, huge[11] = 0x7f;  // the marker set count
    const auto r = decode_natnet(huge.data(), huge.size(), v, m);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.error.find("FRAMEOFDATA"), std::string::npos) << r.error;
  }
  const std::uint8_t unknown[] = {0x63, 0, 0, 0};
  NatNetMessage m;
  EXPECT_NE(decode_natnet(unknown, 4, {3, 0}, m).error.find("unknown NatNet message id 99"), std::string::npos);
  // A 4.1 frame read as 3.0 (or the other way round) does not pass as a frame.
  const auto v41 = encode_natnet(sample_frame(), {4, 1});
  EXPECT_FALSE(decode_natnet(v41.data(), v41.size(), {3, 0}, m).ok());
}

TEST(NatNetMessage, DevicesAndCamerasInAModelAreReadPast) {
  std::vector<std::uint8_t> m{5, 0, 0, 0};  // MODELDEF, size patched below
  auto i32 = [&](std::int32_t v) { m.insert(m.end(), reinterpret_cast<std::uint8_t*>(&v), reinterpret_cast<std::uint8_t*>(&v) + 4); };
  auto str = [&](const std::string& s) { m.insert(m.end(), s.begin(), s.end()), m.push_back(0); };
  i32(3);
  i32(4), i32(9), str("Delsys"), str("SN-1"), i32(1), i32(0), i32(2), str("EMG1"), str("EMG2");  // a device
  i32(5), str("Cam 1"), m.resize(m.size() + 28, 0);                                               // a camera
  i32(0), str("Actor"), i32(1), str("LFHD");                                                      // a marker set
  m[2] = static_cast<std::uint8_t>(m.size() - 4);
  const auto d = decoded<NatNetModelDef>(m);
  EXPECT_EQ(d.other_descriptions, 2u);
  ASSERT_EQ(d.marker_sets.size(), 1u);
  EXPECT_EQ(d.marker_sets[0].markers, std::vector<std::string>{"LFHD"});
}
