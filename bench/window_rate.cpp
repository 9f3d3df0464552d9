// Training-window synthesis rate: windows/s on one core (target >= 2,000), per-window p50 / p99 /
// max, then the background stream with two threads. Needs ../shared/data (or a path argument).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "usolver/core/data_dir.hpp"
#include "usolver/motion/window_stream.hpp"

using namespace usolver::motion;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : usolver::shared_data_dir();
  const int count = argc > 2 ? std::stoi(argv[2]) : 4000;
  const auto lib = MotionLibrary::load(data, load_skeleton_profile(default_skeleton_profile_path()),
                                       load_data_split(default_data_split_path()), {Split::train}, 2);
  WindowConfig config;  // T = 64, the training corruption and randomisation
  const WindowGenerator gen(lib, Split::train, load_marker_layout(default_marker_layout_path()), config);
  std::printf("train split: %zu takes, %zu distinct windows (T = %d, stride %d), %d markers, %d joints\n",
              lib.takes.size(), gen.size(), config.frames, config.stride, gen.markers(), gen.joints());
  WindowSample s;
  std::vector<double> us;
  const auto t0 = Clock::now();
  for (int i = 0; i < count; ++i) {
    const auto a = Clock::now();
    gen.generate(static_cast<std::uint64_t>(i), s);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
  }
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  std::sort(us.begin(), us.end());
  std::printf("one core:   %.0f windows/s; per window p50 %.0f us, p99 %.0f us, max %.0f us\n", count / secs,
              us[us.size() / 2], us[us.size() * 99 / 100], us.back());
  {
    WindowStream stream(gen, 64, 2);
    WindowBatch b;
    const auto t1 = Clock::now();
    const int batches = count / 64;
    for (int i = 0; i < batches; ++i) stream.next(b);
    const double s2 = std::chrono::duration<double>(Clock::now() - t1).count();
    std::printf("stream, 2 threads, batch 64: %.0f windows/s\n", batches * 64 / s2);
  }
}
