#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace usolver {

/// The 3D points of a C3D file, in millimetres, in the file's own (world) frame.
struct C3dTake {
  std::string path;
  std::vector<std::string> labels;  ///< POINT:LABELS then LABELS2...; "*<n>" where a label is absent
  double rate_hz = 0;               ///< POINT:RATE (header rate when absent)
  std::string units;                ///< POINT:UNITS as stored ("mm", "cm", "m")
  std::int64_t first_frame = 1;     ///< C3D frame number of the first frame (1-based)
  std::int64_t frame_count = 0;
  int point_count = 0;
  std::string processor;            ///< "Intel", "DEC" or "MIPS"
  bool float_storage = false;
  std::vector<std::string> warnings;  ///< oddities tolerated while reading, one line each
  std::vector<float> positions_mm;  ///< p_WM, frame_count * point_count * 3
  std::vector<std::uint8_t> valid;  ///< frame_count * point_count; 0 where residual < 0

  const float* position(std::int64_t frame, int point) const {
    return positions_mm.data() + (frame * point_count + point) * 3;
  }
  bool is_valid(std::int64_t frame, int point) const { return valid[frame * point_count + point] != 0; }
};

/// Reads a C3D file (Intel, DEC or MIPS processor; int16 or float storage; more than 65535
/// frames via TRIAL:ACTUAL_*_FIELD or POINT:FRAMES). Throws BadInputError naming the file and
/// what is wrong: never a silent misread.
C3dTake read_c3d(const std::string& path);

}  // namespace usolver
