#pragma once
// The Savitzky-Golay filter (Savitzky and Golay 1964): each sample replaced by a least-squares
// polynomial through its neighbours. The post-filter the U-Solver and Holden papers discuss for
// per-frame solvers; docs/baselines.md shows what it does to the ResNet baseline.
#include <vector>

namespace usolver::motion {

struct SavitzkyGolay {
  int window = 15;      ///< frames in each fit (odd)
  int order = 2;        ///< polynomial degree, below window
  bool causal = false;  ///< fit frames t-window+1 .. t (live: no future frames); else centred on t
};

/// Filters frames * channels values (frame-major) in place, every channel on its own. Centred:
/// near the ends each frame uses the nearest full window, evaluated at its own position in it.
/// Causal: the first window - 1 frames pass as they are. Takes shorter than the window too. Throws
/// std::invalid_argument for an even window or an order not below it.
void savitzky_golay(const SavitzkyGolay& filter, int frames, int channels, std::vector<float>& values);

}  // namespace usolver::motion
