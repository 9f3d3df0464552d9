#pragma once
// Writes 3D points as a standard C3D file (Intel processor, float storage), the format every
// C3D viewer and importer reads.
#include <string>

#include "usolver/replay/c3d_reader.hpp"

namespace usolver {

/// Writes take.labels / rate_hz / first_frame / frame_count / positions_mm / valid (units mm).
/// Points with valid == 0 get residual -1 and zero coordinates. Throws BadInputError for more
/// than 255 points, more than 65535 frames, labels longer than 32 characters, or an unwritable path.
void write_c3d(const std::string& path, const C3dTake& take);

}  // namespace usolver
