#pragma once
#include <cstdint>
#include <optional>

namespace usolver {

/// SMPTE timecode of a frame; see transport/wire/schema/common.fbs for field meanings.
struct Timecode {
  std::uint8_t hours = 0, minutes = 0, seconds = 0, frames = 0;
  std::uint16_t subframe = 0;
  std::uint16_t subframes_per_frame = 1;
  std::uint32_t rate_num = 30, rate_den = 1;
  bool drop_frame = false;
};

/// Non-drop timecode of a capture frame, counted from 00:00:00:00 at frame 0. The timecode rate
/// is the capture rate when it is at most 30 Hz, otherwise the largest of 30, 25, 24 that divides
/// it (120 Hz -> 30 fps with 4 subframes). nullopt when no such rate exists (e.g. 173 Hz).
std::optional<Timecode> timecode_for_frame(std::int64_t frame_index, double capture_rate_hz);

}  // namespace usolver
