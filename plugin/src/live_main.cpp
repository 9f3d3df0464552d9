// usolver-live: marker frames in, solved skeletons out, solved by libusolver.so.
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "usolver/plugin/pipeline.hpp"
#include "usolver/plugin/plugin_engine.hpp"
#include "usolver/transport/clock.hpp"
#include "usolver/transport/tool_main.hpp"

int main(int argc, char** argv) {
  using namespace usolver;
  CLI::App app{"Live solver: subscribes to MarkerFrames, publishes SkeletonDefinition, PoseFrame "
               "and Status messages.", "usolver-live"};
  PipelineOptions options;
  PluginEngineOptions engine;
  double duration_s = 0;
  app.add_option("--in", options.in_endpoint, "endpoint to connect for MarkerFrames")->capture_default_str();
  app.add_option("--out", options.out_endpoint, "endpoint to bind for poses")->capture_default_str();
  app.add_option("--solver", engine.solver, "usolver (the network) or cluster (classical, approximate)")
      ->check(CLI::IsMember({"usolver", "cluster"}))->capture_default_str();
  app.add_option("--model", engine.model_path, "U-Solver model file (default: the shipped model)");
  app.add_option("--output-profile", engine.output_profile,
                 "units and axes of the poses: raw (mm, Z up, right-handed), unreal (cm, Z up, "
                 "left-handed, Live Link order) or unity (m, Y up, left-handed)")
      ->check(CLI::IsMember({"raw", "unreal", "unity"}))->capture_default_str();
  app.add_option("--profile", engine.marker_profile, "marker profile JSON of the cluster solver (default: shipped)");
  app.add_option("--threads", engine.threads, "LibTorch threads of a window network solver (a streaming model solves on the solve thread)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--lookahead", engine.lookahead_frames, "frames of lookahead (0 = causal)")
      ->check(CLI::Range(0, 63))->capture_default_str();
  app.add_option("--duration", duration_s, "stop after this many seconds (0 = until Ctrl-C)");
  return tool_main(app, argc, argv, [&] {
    auto solver = std::make_unique<PluginEngine>(engine);
    const auto info = solver->info();
    const auto skeleton = solver->skeleton("");
    spdlog::info("solver: {} ({}), {} joints, output profile {} ({}, {} up, {}-handed)", info.description,
                 info.model, skeleton.joint_names.size(), skeleton.profile, skeleton.length_unit,
                 skeleton.up_axis, skeleton.handedness);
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
