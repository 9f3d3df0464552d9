// Replay pacing jitter: how late each frame leaves against its absolute deadline, at 120 and
// 240 Hz, measured with the Pacer usolver-replay uses. Usage: usolver-bench-pacing [seconds]
#include <cstdio>
#include <cstdlib>

#include "usolver/replay/pacer.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/latency_summary.hpp"

int main(int argc, char** argv) {
  using namespace usolver;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  for (double rate : {120.0, 240.0}) {
    Pacer pacer(1.0);
    const auto frames = static_cast<long>(seconds * rate);
    std::vector<double> late_us;
    for (long i = 0; i < frames; ++i) {
      const auto deadline = pacer.wait_until(static_cast<std::uint64_t>(static_cast<double>(i) * 1e9 / rate));
      late_us.push_back(static_cast<double>(monotonic_ns() - deadline) / 1e3);
    }
    const auto s = summarize(late_us);
    std::printf("%3.0f Hz, %ld frames: lateness p50 %.1f us   p99 %.1f us   max %.1f us\n", rate, frames, s.p50, s.p99, s.max);
  }
  return 0;
}
