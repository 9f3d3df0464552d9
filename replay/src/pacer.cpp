#include "usolver/replay/pacer.hpp"

#include <ctime>

#include "usolver/core/clock.hpp"

namespace usolver {

Pacer::Pacer(double speed) : speed_(speed), start_ns_(monotonic_ns()) {}

void Pacer::restart() noexcept { start_ns_ = monotonic_ns(); }

std::uint64_t Pacer::wait_until(std::uint64_t offset_ns) noexcept {
  if (speed_ <= 0) return monotonic_ns();
  const auto deadline = start_ns_ + static_cast<std::uint64_t>(static_cast<double>(offset_ns) / speed_);
  timespec ts{static_cast<time_t>(deadline / 1'000'000'000), static_cast<long>(deadline % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
  return deadline;
}

}  // namespace usolver
