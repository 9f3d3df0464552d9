#include "usolver/wire/codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace usolver;

namespace {
MarkerFrame sample_frame() {
  MarkerFrame f;
  f.subject = "Bastian";
  f.frame_number = 1234;
  f.capture_time_ns = 1'700'000'000'000'000'000ull;
  f.frame_rate_hz = 120.f;
  f.timecode = timecode_for_frame(1234, 120.0);
  f.names = {"Bastian:LFHD", "Bastian:RFHD", "*0"};
  f.positions_mm = {{1.f, 2.f, 3.f}, {4.f, 5.f, 6.f}, {0.f, 0.f, 0.f}};
  f.validity = {MarkerValidity::valid, MarkerValidity::occluded, MarkerValidity::missing};
  return f;
}

std::vector<std::uint8_t> copy(ByteView v) { return {v.data, v.data + v.size}; }
ByteView view(const std::vector<std::uint8_t>& b) { return {b.data(), b.size()}; }
}  // namespace

TEST(Codec, MarkerFrameRoundTrip) {
  Encoder enc;
  const auto in = sample_frame();
  const auto bytes = copy(enc.encode(in));
  MarkerFrame out;
  ASSERT_EQ(decode(view(bytes), out), DecodeError::none);
  EXPECT_EQ(out.subject, in.subject);
  EXPECT_EQ(out.frame_number, in.frame_number);
  EXPECT_EQ(out.capture_time_ns, in.capture_time_ns);
  EXPECT_EQ(out.names, in.names);
  ASSERT_TRUE(out.timecode);
  EXPECT_EQ(out.timecode->subframe, in.timecode->subframe);
  EXPECT_EQ(out.validity, in.validity);
  EXPECT_FLOAT_EQ(out.positions_mm[1].y, 5.f);
}

TEST(Codec, PoseSkeletonStatusRoundTrip) {
  Encoder enc;
  PoseFrame p;
  p.subject = "s";
  p.frame_number = 7;
  p.receive_time_ns = 10;
  p.publish_time_ns = 20;
  p.lookahead_frames = 2;
  p.joints.resize(2);
  p.joints[1].global_translation = {1, 2, 3};
  p.joints[1].local_rotation = {0.f, 1.f, 0.f, 0.f};
  p.confidence = {1.f, 0.5f};
  p.quality = 0.75f;
  PoseFrame po;
  ASSERT_EQ(decode(enc.encode(p), po), DecodeError::none);
  EXPECT_EQ(po.frame_number, 7);
  EXPECT_EQ(po.lookahead_frames, 2);
  EXPECT_FALSE(po.timecode);
  EXPECT_FLOAT_EQ(po.joints[1].global_translation.z, 3.f);
  EXPECT_FLOAT_EQ(po.joints[1].local_rotation.x, 1.f);
  EXPECT_FLOAT_EQ(po.confidence[1], 0.5f);

  SkeletonDefinition d;
  d.subject = "s";
  d.joint_names = {"root", "lfemur"};
  d.parents = {-1, 0};
  d.rest_offsets = {{0, 0, 950}, {-90, -80, 0}};
  d.version = skeleton_version(d);
  SkeletonDefinition dout;
  ASSERT_EQ(decode(enc.encode(d), dout), DecodeError::none);
  EXPECT_EQ(dout.version, d.version);
  EXPECT_EQ(skeleton_version(dout), d.version);
  EXPECT_EQ(dout.parents, d.parents);

  StatusReport s;
  s.solver = "cluster";
  s.skipped = 3;
  s.source_restarts = 4;
  s.refused = 5;
  StatusReport sout;
  ASSERT_EQ(decode(enc.encode(s), sout), DecodeError::none);
  EXPECT_EQ(sout.solver, "cluster");
  EXPECT_EQ(sout.skipped, 3u);
  EXPECT_EQ(sout.source_restarts, 4u);
  EXPECT_EQ(sout.refused, 5u);
}

TEST(Codec, EveryTruncationIsRejected) {
  Encoder enc;
  const auto bytes = copy(enc.encode(sample_frame()));
  MarkerFrame out;
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_NE(decode(ByteView{bytes.data(), n}, out), DecodeError::none) << "prefix of " << n << " bytes";
}

TEST(Codec, RandomAndCorruptedBuffersNeverCrash) {
  Encoder enc;
  const auto good = copy(enc.encode(sample_frame()));
  std::mt19937 rng(42);
  MarkerFrame out;
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    auto b = good;
    if (i % 2) {
      for (auto& c : b) c = static_cast<std::uint8_t>(rng());
    } else {
      for (int k = 0; k < 4; ++k) b[rng() % b.size()] = static_cast<std::uint8_t>(rng());
    }
    if (decode(view(b), out) == DecodeError::none) {
      ++accepted;  // a flipped float byte is still a valid frame; its sizes must be consistent
      EXPECT_EQ(out.names.size(), out.positions_mm.size());
      EXPECT_EQ(out.names.size(), out.validity.size());
    }
  }
  EXPECT_LT(accepted, 20000);
}

TEST(Codec, WrongIdentifierIsNamed) {
  Encoder enc;
  PoseFrame p;
  const auto pose = copy(enc.encode(p));
  MarkerFrame out;
  EXPECT_EQ(decode(view(pose), out), DecodeError::wrong_identifier);
  EXPECT_NE(to_string(DecodeError::wrong_identifier).find("identifier"), std::string_view::npos);
}

TEST(Codec, TooManyMarkersIsRejected) {
  Encoder enc;
  MarkerFrame f = sample_frame();
  f.names.assign(max_markers_per_frame + 1, "M");
  f.positions_mm.assign(f.names.size(), {});
  f.validity.assign(f.names.size(), MarkerValidity::valid);
  MarkerFrame out;
  EXPECT_EQ(decode(enc.encode(f), out), DecodeError::too_many_markers);
}

TEST(Codec, MismatchedLengthsAreRejected) {
  Encoder enc;
  MarkerFrame f = sample_frame();
  f.validity.pop_back();
  MarkerFrame out;
  EXPECT_EQ(decode(enc.encode(f), out), DecodeError::length_mismatch);
}

// A hierarchy whose parent does not precede its joint (a cycle, a self-parent, an index out of
// range) is its own error, not a length mismatch.
TEST(Codec, ABadHierarchyIsNamedAsSuch) {
  Encoder enc;
  for (const std::vector<std::int16_t>& parents : {std::vector<std::int16_t>{-1, 1}, {-1, 5}, {-1, -2}, {1, 0}}) {
    SkeletonDefinition d;
    d.subject = "s";
    d.joint_names = {"root", "child"};
    d.parents = parents;
    d.rest_offsets = {{0, 0, 0}, {0, 0, 100}};
    SkeletonDefinition out;
    EXPECT_EQ(decode(enc.encode(d), out), DecodeError::bad_hierarchy) << parents[0] << " " << parents[1];
    EXPECT_NE(to_string(DecodeError::bad_hierarchy), to_string(DecodeError::length_mismatch));
  }
}

TEST(Codec, NanPositionsSurviveDecodeForTheMapperToReject) {
  Encoder enc;
  MarkerFrame f = sample_frame();
  f.positions_mm[0].x = std::nanf("");
  MarkerFrame out;
  ASSERT_EQ(decode(enc.encode(f), out), DecodeError::none);
  EXPECT_TRUE(std::isnan(out.positions_mm[0].x));
}
