#include "usolver/core/clock.hpp"

#include <ctime>

namespace usolver {
namespace {
std::uint64_t read(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}
}  // namespace

std::uint64_t wall_clock_ns() noexcept { return read(CLOCK_REALTIME); }
std::uint64_t monotonic_ns() noexcept { return read(CLOCK_MONOTONIC); }

}  // namespace usolver
