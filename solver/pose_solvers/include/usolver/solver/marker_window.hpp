#pragma once
#include <cstdint>

namespace usolver {

/// A read-only view of the last `frames` marker frames of one subject, oldest first, in the
/// profile's marker-slot order. Positions p_WM in mm, world frame W, row-major
/// [frames][markers][3]; unobserved markers are zeros, as the network expects.
struct MarkerWindow {
  int frames = 0;
  int markers = 0;
  const float* positions_mm = nullptr;  ///< frames * markers * 3
  const std::uint8_t* observed = nullptr;  ///< frames * markers; 1 = measured this frame

  const float* position(int frame, int marker) const {
    return positions_mm + (static_cast<long>(frame) * markers + marker) * 3;
  }
  bool is_observed(int frame, int marker) const {
    return observed[static_cast<long>(frame) * markers + marker] != 0;
  }
};

}  // namespace usolver
