#pragma once
#include <cstdint>

#include "usolver/replay/c3d_reader.hpp"
#include "usolver/wire/marker_frame.hpp"

namespace usolver {

/// Fills `frame` with frame `index` (0-based) of a C3D take as a capture system would send it:
/// every label, p_WM in mm, invalid points as occluded, the C3D frame number and its timecode.
/// Subject, capture time and rate are the caller's; buffers are reused between calls.
void fill_marker_frame(const C3dTake& take, std::int64_t index, MarkerFrame& frame);

}  // namespace usolver
