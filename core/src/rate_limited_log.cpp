#include "usolver/core/rate_limited_log.hpp"

#include <spdlog/spdlog.h>

#include "usolver/core/clock.hpp"

namespace usolver {

void RateLimitedLog::warn(std::string_view message) {
  const auto now = monotonic_ns();
  if (logged_once_ && now - last_ns_ < interval_ns_) {
    ++suppressed_;
    return;
  }
  if (suppressed_ > 0)
    spdlog::warn("{} ({} similar messages suppressed)", message, suppressed_);
  else
    spdlog::warn("{}", message);
  suppressed_ = 0;
  last_ns_ = now;
  logged_once_ = true;
}

}  // namespace usolver
