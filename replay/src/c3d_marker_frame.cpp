#include "usolver/replay/c3d_marker_frame.hpp"

namespace usolver {

void fill_marker_frame(const C3dTake& take, std::int64_t index, MarkerFrame& frame) {
  if (frame.names != take.labels) frame.names = take.labels;
  const auto n = static_cast<std::size_t>(take.point_count);
  frame.positions_mm.resize(n);
  frame.validity.resize(n);
  for (int p = 0; p < take.point_count; ++p) {
    const float* xyz = take.position(index, p);
    frame.positions_mm[static_cast<std::size_t>(p)] = {xyz[0], xyz[1], xyz[2]};
    frame.validity[static_cast<std::size_t>(p)] = take.is_valid(index, p) ? MarkerValidity::valid : MarkerValidity::occluded;
  }
  frame.frame_number = take.first_frame + index;
  frame.timecode = timecode_for_frame(frame.frame_number, take.rate_hz);
}

}  // namespace usolver
