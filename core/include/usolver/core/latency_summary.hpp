#pragma once
#include <cstddef>
#include <vector>

namespace usolver {

/// p50 / p99 / p99.9 / max of a set of samples, in the samples' own unit (p99.9 tells a tail of
/// many slow samples from one stall).
struct LatencySummary {
  double p50 = 0, p99 = 0, p999 = 0, max = 0;
  std::size_t count = 0;
};

/// Nearest-rank percentiles; sorts a copy, so call it off the hot path.
LatencySummary summarize(std::vector<double> samples);

}  // namespace usolver
