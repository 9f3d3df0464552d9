// The wire decoders and the live engine's admission on any bytes: every message kind is decoded;
// a MarkerFrame that decodes is mapped onto the shipped profile's marker slots and admitted into a
// subject's window ring, its frame number as sent (with the bytes' tail read as further frame
// numbers, so jumps, wraps and the int64 extremes meet the ring's arithmetic under UBSan).
#include <cstdint>
#include <cstring>
#include <vector>

#include "usolver/plugin/marker_mapper.hpp"
#include "usolver/plugin/window_ring.hpp"
#include "usolver/solver/marker_profile.hpp"
#include "usolver/wire/codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace usolver;
  static const std::vector<std::string> slots = load_marker_profile(default_profile_path()).markers;
  static MarkerMapper mapper(slots);
  static WindowRing ring(32, static_cast<int>(slots.size()));
  static std::vector<float> positions(slots.size() * 3);
  static std::vector<std::uint8_t> observed(slots.size());
  const ByteView bytes{data, size};
  PoseFrame pose;
  SkeletonDefinition skeleton;
  StatusReport status;
  (void)decode(bytes, pose);
  (void)decode(bytes, skeleton);
  (void)decode(bytes, status);
  MarkerFrame frame;
  if (decode(bytes, frame) == DecodeError::none) {
    mapper.map(frame, positions.data(), observed.data());
    (void)mapper.take_new_unknown_labels();
    ring.push({frame.frame_number, frame.capture_time_ns, 0, frame.timecode}, positions.data(), observed.data());
  }
  for (std::size_t at = 0; at + 8 <= size && at < 8 * 64; at += 8) {
    std::int64_t n;
    std::memcpy(&n, data + at, 8);
    const auto a = ring.push({n, 0, 0, std::nullopt}, positions.data(), observed.data());
    if (a.gap < 0 || a.gap >= ring.frames()) __builtin_trap();  // the ring's own promise
  }
  return 0;
}
