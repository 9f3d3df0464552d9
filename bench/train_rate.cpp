// Training throughput (issue 19): each shipped configuration trained for a fixed number of steps
// on real synthesised windows, today's path (one graph, LibTorch's intra-op threads) and the fast
// path (fused attention; the batch split between replicas, one thread each) side by side in one run: windows/s,
// their ratio, and the arithmetic rate against the matrix-product peak measured in the same run.
// Usage: usolver-bench-train [--steps N] [--replicas R] [--fast-batch B] [--json FILE] [--data DIR]
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "usolver/core/data_dir.hpp"
#include "usolver/motion/data_split.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/motion_library.hpp"
#include "usolver/motion/skeleton_profile.hpp"
#include "usolver/motion/window_stream.hpp"
#include "usolver/network/trainer.hpp"
#include "usolver/network/training_flops.hpp"
#include "usolver/network/usolver_model.hpp"

using namespace usolver;
using namespace usolver::motion;
using namespace usolver::network;

namespace {

struct Config {
  const char* name;
  NetworkConfig net;
  int batch;  // today's: what the shipped model was trained with
};

std::vector<Config> shipped_configs() {
  NetworkConfig window;
  window.d_model = 32, window.frames = 32, window.heads = 4, window.stages = 2;
  NetworkConfig stream = window;
  stream.causal = true, stream.lookback = 32, stream.man_kernel = 4;
  NetworkConfig big = window;
  big.d_model = 64, big.frames = 64;
  return {{"window", window, 32}, {"stream", stream, 32}, {"d64-t64", big, 32}};
}

// Windows per second over `steps` steps after two warm-up steps, cycling through `batches`.
double windows_per_s(const ModelInfo& info, TrainOptions options, const std::vector<WindowBatch>& batches, int steps) {
  Trainer trainer(info, options);
  for (int i = 0; i < 2; ++i) trainer.step(batches[static_cast<std::size_t>(i) % batches.size()]);
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t windows = 0;
  for (int i = 0; i < steps; ++i) {
    const auto& b = batches[static_cast<std::size_t>(i) % batches.size()];
    trainer.step(b);
    windows += b.size;
  }
  return static_cast<double>(windows) / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<WindowBatch> make_batches(const WindowGenerator& gen, int size, int count) {
  WindowStream stream(gen, size, 1);
  std::vector<WindowBatch> out(static_cast<std::size_t>(count));
  for (auto& b : out) stream.next(b);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Training throughput of the shipped configurations: today's path against the fast one.", "usolver-bench-train"};
  int steps = 8, replicas = static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), fast_batch = 0, threads = replicas;
  std::string json_path, data = shared_data_dir();
  std::vector<std::string> only;
  std::string ablation;
  bool fast_only = false;
  app.add_option("--steps", steps, "timed steps per path and configuration")->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--threads", threads, "LibTorch intra-op threads of today's path (the cores)")->capture_default_str();
  app.add_option("--replicas", replicas, "the fast path's network copies, one thread each")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--fast-batch", fast_batch, "the fast path's windows per step (default: today's)")->check(CLI::Range(0, 4096));
  app.add_option("--config", only, "only these configurations (window, stream, d64-t64)");
  app.add_option("--ablation", ablation, "train this Table 5 ablation instead (no-spatial, no-temporal, no-man, ...): "
                 "what a component costs is the difference")->check(CLI::IsMember(NetworkConfig::ablations()));
  app.add_flag("--fast-only", fast_only, "time the fast path alone (for a profiler); ratios are then 0");
  app.add_option("--json", json_path, "write {\"configs\": [...]} here");
  app.add_option("--data", data, "the training data folder (../shared/data)");
  CLI11_PARSE(app, argc, argv);

  configure_torch(threads);
  const double peak = measure_matmul_gflops();
  const MotionLibrary lib = MotionLibrary::load(data, load_skeleton_profile(default_skeleton_profile_path()),
                                                load_data_split(default_data_split_path()), {Split::train}, 2);
  const MarkerLayout layout = load_marker_layout(default_marker_layout_path());
  std::printf("matrix product peak (512 x 512, %d threads): %.0f GFLOP/s\n", threads, peak);
  std::printf("| config | batch today / fast | today (windows/s) | fast, %d replicas (windows/s) | ratio | FLOP/window | fast GFLOP/s | of peak |\n", replicas);
  std::printf("|---|---|---|---|---|---|---|---|\n");
  nlohmann::json configs = nlohmann::json::array();
  for (const auto& c : shipped_configs()) {
    if (!only.empty() && std::find(only.begin(), only.end(), c.name) == only.end()) continue;
    NetworkConfig net = c.net;
    net.ablation = ablation;
    const ModelInfo info = training_model_info(lib, layout, net);
    WindowConfig wc;
    wc.frames = c.net.frames;
    const WindowGenerator gen(lib, Split::train, layout, wc);
    const int fb = fast_batch > 0 ? fast_batch : c.batch;
    const auto today_batches = make_batches(gen, c.batch, 4);
    const auto fast_batches = fb == c.batch ? today_batches : make_batches(gen, fb, 4);
    TrainOptions today;
    TrainOptions fast;
    fast.replicas = replicas;
    fast.fused_attention = true;
    const double reference = fast_only ? 0.0 : windows_per_s(info, today, today_batches, steps);
    const double quick = windows_per_s(info, fast, fast_batches, steps);
    const double flops = training_flops_per_window(info.config);
    const double gflops = quick * flops / 1e9;
    std::printf("| %s | %d / %d | %.1f | %.1f | %.2f | %.3g | %.1f | %.1f %% |\n", c.name, c.batch, fb, reference, quick, reference > 0 ? quick / reference : 0.0,
                flops, gflops, 100 * gflops / peak);
    std::fflush(stdout);
    configs.push_back({{"name", c.name}, {"reference_windows_per_s", reference}, {"fast_windows_per_s", quick},
                       {"ratio", reference > 0 ? quick / reference : 0.0}, {"fast_gflops", gflops}, {"peak_gflops", peak},
                       {"flops_per_window", flops}, {"reference_batch", c.batch}, {"fast_batch", fb}, {"replicas", replicas}});
  }
  if (!json_path.empty()) std::ofstream(json_path) << nlohmann::json{{"configs", configs}}.dump(1) << "\n";
  return 0;
}
