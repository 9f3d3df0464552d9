#include "usolver/motion/corruption.hpp"

#include <algorithm>
#include <cmath>

namespace usolver::motion {

CorruptionConfig training_corruption() {
  CorruptionConfig c;
  c.gap_rate = 0.002;  // with 5-60 frame gaps: about 6 % of samples, beside Holden's occlusion
  c.swap_rate = 0.1;
  return c;
}

void corrupt_markers(const CorruptionConfig& c, Rng& rng, int frames, int markers, const std::vector<int>& neighbour,
                     float* xyz, std::uint8_t* observed) {
  const std::size_t n = static_cast<std::size_t>(frames) * markers;
  std::fill(observed, observed + n, std::uint8_t{1});
  if (c.swap_rate > 0 && markers > 1 && rng.uniform() < c.swap_rate) {
    const int a = rng.uniform_int(0, markers - 1), b = neighbour[a];
    const int length = rng.uniform_int(std::min(c.swap_min_frames, frames), frames);
    const int start = rng.uniform_int(0, frames - length);
    for (int t = start; t < start + length; ++t)
      for (int k = 0; k < 3; ++k) std::swap(xyz[(t * markers + a) * 3 + k], xyz[(t * markers + b) * 3 + k]);
  }
  const double p_occlude = std::min(std::abs(rng.normal() * c.sigma_occlusion), 2 * c.sigma_occlusion);
  const double p_shift = std::min(std::abs(rng.normal() * c.sigma_shift), 2 * c.sigma_shift);
  for (std::size_t i = 0; i < n; ++i) {
    if (p_shift > 0 && rng.uniform() < p_shift)
      for (int k = 0; k < 3; ++k) xyz[i * 3 + k] += static_cast<float>(rng.uniform(-c.beta_mm, c.beta_mm));
    if (p_occlude > 0 && rng.uniform() < p_occlude) observed[i] = 0;
  }
  if (c.gap_rate > 0)
    for (int m = 0; m < markers; ++m)
      for (int t = 0; t < frames; ++t)
        if (rng.uniform() < c.gap_rate) {
          const int end = std::min(frames, t + rng.uniform_int(c.gap_min_frames, c.gap_max_frames));
          for (; t < end; ++t) observed[t * markers + m] = 0;
        }
  for (std::size_t i = 0; i < n; ++i)
    if (!observed[i]) xyz[i * 3] = xyz[i * 3 + 1] = xyz[i * 3 + 2] = 0.f;
}

}  // namespace usolver::motion
