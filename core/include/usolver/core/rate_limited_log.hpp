#pragma once
#include <cstdint>
#include <string_view>

namespace usolver {

/// Logs a warning at most once per interval and says how many were suppressed in between,
/// so a flood of bad messages cannot flood the log.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::uint64_t interval_ns = 1'000'000'000) : interval_ns_(interval_ns) {}
  void warn(std::string_view message);

 private:
  std::uint64_t interval_ns_;
  std::uint64_t last_ns_ = 0;
  std::uint64_t suppressed_ = 0;
  bool logged_once_ = false;
};

}  // namespace usolver
