#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "usolver/wire/timecode.hpp"
#include "usolver/wire/vec.hpp"

namespace usolver {

enum class MarkerValidity : std::uint8_t { valid = 0, occluded = 1, missing = 2 };

/// One labeled marker frame of one subject, as a capture system sends it.
struct MarkerFrame {
  std::string subject;
  std::int64_t frame_number = 0;       ///< source frame number (C3D frame number on replay)
  std::uint64_t capture_time_ns = 0;   ///< host clock, ns since Unix epoch
  float frame_rate_hz = 0.f;           ///< nominal capture rate; 0 when unknown
  std::optional<Timecode> timecode;
  std::vector<std::string> names;      ///< labels, possibly "subject:" prefixed
  std::vector<Vec3f> positions_mm;     ///< p_WM in millimetres, world frame W
  std::vector<MarkerValidity> validity;
};

}  // namespace usolver
