#pragma once
#include <cstdint>
#include <vector>

#include "usolver/core/latency_summary.hpp"

namespace usolver {

/// Percentiles of a run of any length in constant memory, for a long-running process: one count
/// per whole microsecond up to 100 ms, then per whole millisecond up to 100 s (so an overloaded
/// run's percentiles are true too), an overflow count above, the max exact. All buckets (1.6 MB)
/// are allocated and touched at construction, so resident memory does not grow as samples arrive.
class LatencyHistogram {
 public:
  LatencyHistogram();

  void add(double us) noexcept;
  /// p50 / p99 / p99.9 by nearest rank, each the upper edge of its bucket (1 us, or 1 ms past
  /// 100 ms; at most the max); in us.
  LatencySummary summary() const;

 private:
  static constexpr std::size_t fine_ = 100'000;   // 1 us buckets: [0, 100 ms)
  static constexpr std::size_t coarse_ = 99'900;  // 1 ms buckets: [100 ms, 100 s)
  static constexpr std::size_t buckets_ = fine_ + coarse_;
  std::vector<std::uint64_t> counts_;  // buckets_ of them, then one for all above
  std::uint64_t total_ = 0;
  double max_ = 0;
};

}  // namespace usolver
