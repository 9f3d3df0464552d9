#include "usolver/wire/timecode.hpp"

#include <cmath>

namespace usolver {

std::optional<Timecode> timecode_for_frame(std::int64_t frame_index, double capture_rate_hz) {
  const auto rate = static_cast<long>(std::lround(capture_rate_hz));
  if (rate <= 0 || std::abs(capture_rate_hz - rate) > 1e-3 || frame_index < 0) return std::nullopt;
  long tc_rate = 0;
  if (rate <= 30) {
    tc_rate = rate;
  } else {
    for (long candidate : {30L, 25L, 24L})
      if (rate % candidate == 0) {
        tc_rate = candidate;
        break;
      }
  }
  if (tc_rate == 0) return std::nullopt;
  const long sub = rate / tc_rate;
  const std::int64_t tc_frames = frame_index / sub;
  Timecode t;
  t.subframe = static_cast<std::uint16_t>(frame_index % sub);
  t.subframes_per_frame = static_cast<std::uint16_t>(sub);
  t.rate_num = static_cast<std::uint32_t>(tc_rate);
  t.rate_den = 1;
  t.frames = static_cast<std::uint8_t>(tc_frames % tc_rate);
  const std::int64_t secs = tc_frames / tc_rate;
  t.seconds = static_cast<std::uint8_t>(secs % 60);
  t.minutes = static_cast<std::uint8_t>((secs / 60) % 60);
  t.hours = static_cast<std::uint8_t>((secs / 3600) % 24);
  return t;
}

}  // namespace usolver
