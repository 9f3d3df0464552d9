#pragma once
// Turns clean synthetic markers into "raw" ones: Holden 2018's occlusion and shift noise (as the
// U-Solver and MoCap-Solver papers train with), plus real-looking gaps and label swaps.
#include <cstdint>
#include <vector>

#include "usolver/motion/rng.hpp"

namespace usolver::motion {

struct CorruptionConfig {
  // Holden 2018: per window, occlusion probability min(|N(0, sigma_occlusion)|, 2 sigma_occlusion)
  // and shift probability min(|N(0, sigma_shift)|, 2 sigma_shift); shifts uniform in +-beta.
  double sigma_occlusion = 0.1;
  double sigma_shift = 0.1;
  double beta_mm = 300.0;
  // Occlusion gaps: per marker and frame, a gap starts with this probability and lasts a uniform
  // number of frames in [gap_min_frames, gap_max_frames].
  double gap_rate = 0.0;
  int gap_min_frames = 5, gap_max_frames = 60;
  // Mislabels: per window, with this probability one marker swaps positions with its nearest
  // neighbour for a uniform span of [swap_min_frames, window] frames.
  double swap_rate = 0.0;
  int swap_min_frames = 5;

  bool clean() const { return sigma_occlusion <= 0 && sigma_shift <= 0 && gap_rate <= 0 && swap_rate <= 0; }
};

/// The realistic training default: the paper's noise plus gaps and swaps at modest rates.
CorruptionConfig training_corruption();

/// Corrupts `xyz` (frames * markers * 3, mm) in place and writes `observed` (frames * markers;
/// 0 where occluded, whose positions become exactly 0). `neighbour[m]` is the marker a swap
/// exchanges m with (nearest on the body).
void corrupt_markers(const CorruptionConfig& config, Rng& rng, int frames, int markers,
                     const std::vector<int>& neighbour, float* xyz, std::uint8_t* observed);

}  // namespace usolver::motion
