#include "usolver/core/latency_summary.hpp"

#include <algorithm>
#include <cmath>

namespace usolver {

LatencySummary summarize(std::vector<double> s) {
  LatencySummary out;
  out.count = s.size();
  if (s.empty()) return out;
  std::sort(s.begin(), s.end());
  auto rank = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(s.size())));
    return s[std::min(s.size() - 1, i == 0 ? 0 : i - 1)];
  };
  out.p50 = rank(0.50);
  out.p99 = rank(0.99);
  out.p999 = rank(0.999);
  out.max = s.back();
  return out;
}

}  // namespace usolver
