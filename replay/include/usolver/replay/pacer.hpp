#pragma once
#include <cstdint>

namespace usolver {

/// Paces a sequence against absolute deadlines on the monotonic clock, so sleep overshoot never
/// accumulates: event i is due at start + offset_i / speed.
class Pacer {
 public:
  /// speed: 1 = real time, 2 = twice as fast; <= 0 means as fast as possible.
  explicit Pacer(double speed = 1.0);
  /// Restarts the clock: the next offset given is measured from now.
  void restart() noexcept;
  /// Sleeps until the event `offset_ns` after the start is due; returns its deadline (monotonic ns).
  std::uint64_t wait_until(std::uint64_t offset_ns) noexcept;

 private:
  double speed_;
  std::uint64_t start_ns_;
};

}  // namespace usolver
