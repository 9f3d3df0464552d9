#include "usolver/core/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace usolver {

LatencyHistogram::LatencyHistogram() : counts_(buckets_ + 1, 0) {}

void LatencyHistogram::add(double us) noexcept {
  const double clamped = std::max(us, 0.0);  // a clock step backwards counts as 0
  std::size_t k = buckets_;
  if (clamped < static_cast<double>(fine_)) k = static_cast<std::size_t>(clamped);
  else if (clamped < static_cast<double>(fine_) + 1000.0 * static_cast<double>(coarse_))
    k = fine_ + static_cast<std::size_t>((clamped - static_cast<double>(fine_)) / 1000.0);
  ++counts_[k];
  ++total_;
  max_ = std::max(max_, clamped);
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary out;
  out.count = total_;
  if (total_ == 0) return out;
  out.max = max_;
  auto rank = [&](double q) {
    const auto wanted = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total_))));
    std::uint64_t seen = 0;
    for (std::size_t k = 0; k <= buckets_; ++k) {
      seen += counts_[k];
      if (seen < wanted) continue;
      if (k == buckets_) return max_;
      const double upper = k < fine_ ? static_cast<double>(k + 1) : static_cast<double>(fine_) + 1000.0 * static_cast<double>(k - fine_ + 1);
      return std::min(upper, max_);
    }
    return max_;
  };
  out.p50 = rank(0.50);
  out.p99 = rank(0.99);
  out.p999 = rank(0.999);
  return out;
}

}  // namespace usolver
