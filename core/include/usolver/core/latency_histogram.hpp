#pragma once
#include <cstdint>
#include <vector>

#include "usolver/core/latency_summary.hpp"

namespace usolver {

/// Percentiles of a run of any length in constant memory, for a long-running process: one count
/// per whole microsecond up to 100 ms (an overflow count above), the max exact. All buckets are
/// allocated and touched at construction, so resident memory does not grow as samples arrive.
class LatencyHistogram {
 public:
  LatencyHistogram();

  void add(double us) noexcept;
  /// p50 / p99 / p99.9 by nearest rank, each the upper edge of its 1 us bucket (at most the max);
  /// in us.
  LatencySummary summary() const;

 private:
  static constexpr std::size_t buckets_ = 100'000;
  std::vector<std::uint64_t> counts_;  // [k] counts samples in [k, k + 1) us; the last one, all above
  std::uint64_t total_ = 0;
  double max_ = 0;
};

}  // namespace usolver
