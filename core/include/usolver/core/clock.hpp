#pragma once
#include <cstdint>

namespace usolver {

/// Host wall clock (CLOCK_REALTIME) in ns since the Unix epoch: the clock every wire timestamp
/// uses, so stamps from different processes on one host compare directly.
std::uint64_t wall_clock_ns() noexcept;

/// Monotonic clock (CLOCK_MONOTONIC) in ns, for pacing and intervals inside one process.
std::uint64_t monotonic_ns() noexcept;

}  // namespace usolver
