// The streaming solve as the live pipeline runs it, without the pipeline: one frame of the bundled
// capture per period at the capture rate, the thread asleep in between, each frame's wall and CPU
// time recorded. Then a control: fixed arithmetic of the same median cost on the same schedule.
// If the control's tail is as long as the solver's, the tail is the machine's, not the solver's.
// Usage: usolver-bench-paced [seconds=30] [rate_hz=240] [cpu=-1 (no pinning)]
#include <algorithm>
#include "usolver/replay/demo_capture.hpp"
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <vector>

#include "pin_to_cpu.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/network/take_solver.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/solver/network_solver.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/latency_summary.hpp"

namespace {

using namespace usolver;

std::uint64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

struct Run {
  std::vector<double> wall_us, cpu_us;
};

// Calls `frame` once per period for `seconds`, sleeping until each absolute deadline.
Run paced(double seconds, double rate_hz, const std::function<void()>& frame) {
  Run r;
  const auto period_ns = static_cast<std::uint64_t>(1e9 / rate_hz);
  const auto frames = static_cast<std::size_t>(seconds * rate_hz);
  r.wall_us.reserve(frames);
  r.cpu_us.reserve(frames);
  auto deadline = monotonic_ns() + period_ns;
  for (std::size_t i = 0; i < frames; ++i, deadline += period_ns) {
    timespec ts{static_cast<time_t>(deadline / 1'000'000'000), static_cast<long>(deadline % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    const auto w0 = monotonic_ns(), c0 = thread_cpu_ns();
    frame();
    r.cpu_us.push_back(static_cast<double>(thread_cpu_ns() - c0) / 1e3);
    r.wall_us.push_back(static_cast<double>(monotonic_ns() - w0) / 1e3);
  }
  return r;
}

void report(const char* name, const Run& r) {
  const auto w = summarize(r.wall_us), c = summarize(r.cpu_us);
  std::size_t over1 = 0, over2 = 0, over5 = 0;
  for (double us : r.wall_us) {
    over1 += us >= 1000;
    over2 += us >= 2000;
    over5 += us >= 5000;
  }
  std::printf("%-22s %zu frames: wall p50 %.0f us  p99 %.0f us  p99.9 %.0f us  max %.0f us | CPU p50 %.0f us  max %.0f us | "
              "frames >= 1 ms %zu, >= 2 ms %zu, >= 5 ms %zu\n",
              name, w.count, w.p50, w.p99, w.p999, w.max, c.p50, c.max, over1, over2, over5);
}

// Arithmetic on a buffer that stays in L1: `reps` passes of a 64 x 64 matrix-vector product.
float control_work(int reps) {
  static std::vector<float> m(64 * 64, 0.5f), v(64, 1.f), u(64);
  for (int r = 0; r < reps; ++r) {
    for (int i = 0; i < 64; ++i) {
      float s = 0;
      for (int j = 0; j < 64; ++j) s += m[i * 64 + j] * v[j];
      u[i] = s * 1e-3f;
    }
    std::swap(u, v);
  }
  return v[0];
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 30.0;
  const double rate_hz = argc > 2 ? std::atof(argv[2]) : 240.0;
  const int cpu = argc > 3 ? std::atoi(argv[3]) : -1;
  if (!pin_to_cpu(cpu, "usolver-bench-paced")) return 2;
  const C3dTake take = read_c3d(demo_capture_path());
  const auto model = network::StreamingModel::load(default_streaming_model_path());
  std::vector<std::string> missing;
  const auto slotted = motion::to_model_slots({take.labels, static_cast<int>(take.frame_count), take.positions_mm, take.valid},
                                               model.info().markers, &missing);
  network::StreamState stream(model);
  std::vector<float> y(static_cast<std::size_t>(model.info().config.joints) * 9);
  const auto m = static_cast<std::size_t>(slotted.marker_count());
  int t = 0;
  std::printf("%.0f s at %.0f Hz each, cpu %d (-1: not pinned), %s\n", seconds, rate_hz, cpu, demo_capture_path().c_str());
  const Run solve = paced(seconds, rate_hz, [&] {
    network::solve_next_frame(model, stream, &slotted.positions_mm[t * m * 3], &slotted.valid[t * m], y.data());
    t = (t + 1) % slotted.frame_count;
  });
  report("streaming solve", solve);

  // The control's size: as many passes as take the solve's median CPU time.
  const double target_us = summarize(solve.cpu_us).p50;
  const auto c0 = thread_cpu_ns();
  volatile float sink = control_work(1000);
  const double per_rep_us = static_cast<double>(thread_cpu_ns() - c0) / 1e3 / 1000;
  const int reps = std::max(1, static_cast<int>(target_us / per_rep_us));
  report("control (fixed work)", paced(seconds, rate_hz, [&] { sink = control_work(reps); }));
  return 0;
}
