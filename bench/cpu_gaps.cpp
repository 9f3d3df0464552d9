// CPU availability: how long a thread that never sleeps loses its core at a time (to the kernel,
// other processes or the hypervisor). No software on this machine can answer a frame faster than
// the longest such gap, so it bounds the live solver's max latency from below.
// Usage: usolver-bench-cpu-gaps [seconds=60] [cpu=-1 (no pinning)]
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "pin_to_cpu.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/latency_summary.hpp"

int main(int argc, char** argv) {
  using namespace usolver;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const int cpu = argc > 2 ? std::atoi(argv[2]) : -1;
  if (!pin_to_cpu(cpu, "usolver-bench-cpu-gaps")) return 2;
  constexpr std::uint64_t gap_floor_ns = 20'000;  // shorter ones are cache misses and timer ticks
  std::vector<double> gaps_us;
  gaps_us.reserve(1 << 20);
  const std::uint64_t start = monotonic_ns();
  const auto end = start + static_cast<std::uint64_t>(seconds * 1e9);
  std::uint64_t previous = start, lost_ns = 0;
  for (std::uint64_t now = start; now < end; previous = now) {
    now = monotonic_ns();
    if (now - previous >= gap_floor_ns) {
      lost_ns += now - previous;
      if (gaps_us.size() < gaps_us.capacity()) gaps_us.push_back(static_cast<double>(now - previous) / 1e3);
    }
  }
  const double run_s = static_cast<double>(previous - start) / 1e9;
  std::printf("spun %.1f s (cpu %d; -1: not pinned): lost the core %.3f %% of the time in %zu gaps of >= 20 us\n",
              run_s, cpu, 100.0 * static_cast<double>(lost_ns) / 1e9 / run_s, gaps_us.size());
  for (double ms : {0.1, 0.5, 1.0, 2.0, 5.0, 10.0}) {
    std::size_t n = 0;
    for (double g : gaps_us) n += g >= ms * 1e3;
    std::printf("  gaps >= %4.1f ms: %zu (%.1f a minute)\n", ms, n, static_cast<double>(n) * 60.0 / run_s);
  }
  const auto s = summarize(gaps_us);
  std::printf("gap p50 %.1f us   p99 %.1f us   max %.1f us\n", s.p50, s.p99, s.max);
  return 0;
}
