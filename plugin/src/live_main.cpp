// usolver-live: marker frames in, solved skeletons out.
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "usolver/plugin/pipeline.hpp"
#include "usolver/solver/cluster_solver.hpp"
#include "usolver/solver/network_solver.hpp"
#include "usolver/transport/clock.hpp"
#include "usolver/transport/tool_main.hpp"

int main(int argc, char** argv) {
  using namespace usolver;
  CLI::App app{"Live solver: subscribes to MarkerFrames, publishes SkeletonDefinition, PoseFrame "
               "and Status messages.", "usolver-live"};
  PipelineOptions options;
  std::string profile_path = default_profile_path();
  std::string model_path = default_model_path(), solver_name = "usolver";
  int threads = 1;
  double duration_s = 0;
  app.add_option("--in", options.in_endpoint, "endpoint to connect for MarkerFrames")->capture_default_str();
  app.add_option("--out", options.out_endpoint, "endpoint to bind for poses")->capture_default_str();
  app.add_option("--solver", solver_name, "usolver (the network) or cluster (classical, approximate)")
      ->check(CLI::IsMember({"usolver", "cluster"}))->capture_default_str();
  app.add_option("--model", model_path, "U-Solver model file")->capture_default_str();
  app.add_option("--profile", profile_path, "marker profile JSON of the cluster solver")->capture_default_str();
  app.add_option("--threads", threads, "LibTorch threads of the network solver")
      ->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--lookahead", options.lookahead_frames, "frames of lookahead (0 = causal)")
      ->check(CLI::Range(0, 63))->capture_default_str();
  app.add_option("--duration", duration_s, "stop after this many seconds (0 = until Ctrl-C)");
  return tool_main(app, argc, argv, [&] {
    auto solver = solver_name == "cluster" ? make_cluster_solver(load_marker_profile(profile_path))
                                           : make_network_solver(model_path, threads);
    const auto info = solver->info();
    spdlog::info("solver: {} - {} ({}, {} markers, {} joints)", info.name, info.description,
                 info.model, solver->marker_slots().size(), solver->skeleton().joint_names.size());
    Pipeline pipeline(std::move(solver), options);
    pipeline.start();
    spdlog::info("listening on {} -> publishing on {}", options.in_endpoint, options.out_endpoint);
    const auto start = monotonic_ns();
    while (!stop_requested() && !pipeline.failed()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (duration_s > 0 && static_cast<double>(monotonic_ns() - start) / 1e9 >= duration_s) break;
    }
    pipeline.stop();
    const auto c = pipeline.counters();
    const auto l = pipeline.latency_us();
    spdlog::info("frames in {}, poses out {}, dropped {}, skipped {}, rejected {}, duplicates {}, "
                 "solve failures {}, unknown labels {}, NaN markers {}; receive->publish p50 {:.0f} us, "
                 "p99 {:.0f} us, max {:.0f} us",
                 c.frames_in, c.frames_out, c.dropped, c.skipped, c.rejected, c.duplicates,
                 c.solve_failures, c.unknown_labels, c.non_finite, l.p50, l.p99, l.max);
    return pipeline.failed() ? exit_runtime : exit_ok;
  });
}
