// usolver-live: marker frames in, solved skeletons out, solved by libusolver.so.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <string>
#include <thread>

#include "usolver/plugin/pipeline.hpp"
#include "usolver/plugin/plugin_engine.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/tools/curve_flags.hpp"
#include "usolver/tools/stop_flags.hpp"
#include "usolver/tools/tool_main.hpp"

namespace {

// A line of /proc/self/status in kB (VmRSS: resident now, VmHWM: its peak); 0 where unknown.
std::uint64_t proc_status_kb(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) return std::stoull(line.substr(key.size() + 1));
  return 0;
}

// CPU seconds this process used (user + system), for load tests that compare worker counts.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

// "I/N" with 0 <= I < N <= 256, or an error message.
std::string parse_shard(const std::string& text, int& shard, int& shards) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    std::size_t used_i = 0, used_n = 0;
    shard = std::stoi(text.substr(0, slash), &used_i);
    shards = std::stoi(text.substr(slash + 1), &used_n);
    if (used_i != slash || used_n != text.size() - slash - 1) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    return "expected I/N (this worker's index and the worker count, e.g. 0/2), got '" + text + "'";
  }
  if (shards < 1 || shards > 256 || shard < 0 || shard >= shards)
    return "expected 0 <= I < N <= 256 in I/N, got '" + text + "'";
  return {};
}

nlohmann::json latency_ms_json(const usolver::LatencySummary& us) {
  return {{"p50", us.p50 / 1e3}, {"p99", us.p99 / 1e3}, {"p999", us.p999 / 1e3}, {"max", us.max / 1e3}, {"count", us.count}};
}

// Said once a second while it lasts: a live run never loses frames silently.
void warn_if_falling_behind(const usolver::PipelineCounters& now, const usolver::PipelineCounters& before,
                            const std::string& solver) {
  const auto skipped = now.skipped - before.skipped;
  if (skipped == 0) return;
  spdlog::warn("the {} solver is not keeping up: {} of {} frames skipped in the last second ({} of {} in all); "
               "a streaming model (usolver-cmu41-stream, the default when --model is left out) solves every "
               "frame, or free cores (fewer threads elsewhere)",
               solver, skipped, now.frames_in - before.frames_in, now.skipped, now.frames_in);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace usolver;
  CLI::App app{"Live solver: subscribes to MarkerFrames, publishes SkeletonDefinition, PoseFrame "
               "and Status messages.", "usolver-live"};
  PipelineOptions options;
  PluginEngineOptions engine;
  double duration_s = 0;
  bool json = false;
  app.add_option("--in", options.in_endpoint, "where marker frames come from: a ZeroMQ endpoint to connect for MarkerFrames, "
                 "natnet://HOST[:PORT][?local=IP&multicast=GROUP&data_port=N&up=y|z&version=X.Y] (OptiTrack Motive) or "
                 "qtm://HOST[:PORT] (Qualisys QTM); docs/capture-systems.md")->capture_default_str();
  std::string labels;
  app.add_option("--labels", labels, "MAP.json: rename the capture's subjects and markers onto the model's "
                 "({\"subjects\": {...}, \"markers\": {...}}); a name it does not know is reported once");
  app.add_option("--subject", options.capture.subject, "qtm://: the subject of labels without a 'Subject:' prefix (default qtm)");
  app.add_option("--out", options.out_endpoint, "endpoint to bind for poses")->capture_default_str();
  app.add_option("--solver", engine.solver, "usolver (the network), usolver-actor (the streaming network conditioned on each "
                 "subject's actor, the template's until it has one; default model usolver-cmu41-actor), ik (the kinematic fit, "
                 "solving with each subject's actor) or cluster (classical, approximate)")
      ->check(CLI::IsMember({"usolver", "usolver-actor", "ik", "cluster"}))->capture_default_str();
  std::vector<std::string> actors;
  app.add_option("--actor", actors, "SUBJECT=ACTOR.json (repeatable): solve that subject with an actor from usolver-calibrate")
      ->check([](const std::string& v) {
        const auto eq = v.find('=');
        return eq == std::string::npos || eq == 0 || eq + 1 == v.size() ? "expected SUBJECT=ACTOR.json, got '" + v + "'" : std::string();
      });
  bool no_calibration = false;
  app.add_flag("--no-online-calibration", no_calibration, "do not calibrate subjects' actors from their streams");
  bool no_refine = false;
  app.add_flag("--no-refine", no_refine, "publish a network's pose made rigid on the subject's actor where the network put it, "
               "instead of refined onto each frame's markers (the default once a subject has an actor)");
  app.add_option("--freeze-calibration-after", engine.calibration_freeze_s,
                 "stop refining each subject's calibration after this many seconds of its stream (0 = never)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--calibration-nice", engine.calibration_nice, "the online calibration thread's nice value, 0..19: its share "
                 "of a busy core (5: about a quarter against one busy process; 19: what is left, which may be nothing; docs/stage-network.md)")
      ->check(CLI::Range(0, 19))->capture_default_str();
  app.add_option("--model", engine.model_path, "U-Solver model file (default: the shipped streaming model, which solves every frame; "
                 "a window model such as usolver-cmu41 solves the newest window when it can)");
  app.add_option("--output-profile", engine.output_profile,
                 "units and axes of the poses: raw (mm, Z up, right-handed), unreal (cm, Z up, "
                 "left-handed, Live Link order) or unity (m, Y up, left-handed)")
      ->check(CLI::IsMember({"raw", "unreal", "unity"}))->capture_default_str();
  app.add_option("--profile", engine.marker_profile, "marker profile JSON of the cluster solver (default: shipped)");
  app.add_option("--threads", engine.threads, "LibTorch threads of a window network solver (a streaming model solves on the solve thread)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--lookahead", engine.lookahead_frames, "frames of lookahead (0 = causal)")
      ->check(CLI::Range(0, 63))->capture_default_str();
  app.add_option("--max-subjects", engine.max_subjects, "subjects solved at once; frames of further subjects are refused and counted")
      ->check(CLI::Range(1, 1024))->capture_default_str();
  app.add_option("--subject-timeout", engine.subject_timeout_s, "seconds without a frame after which a subject is dropped: "
                 "its slot is free for another name, its skeleton no longer sent, its counters kept in the totals (0 = never)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  app.add_option("--max-marker-distance", engine.max_marker_distance_m, "metres from the capture's origin beyond which a marker "
                 "is treated as missing and counted (out_of_range; 0 = no limit)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  std::string shard = "0/1";
  app.add_option("--shard", shard, "I/N: this worker of N solves the subjects whose name hashes to I (FNV-1a mod N); "
                 "frames of the others are left to their workers. Its Status is 'status/live-I' unless --name says otherwise")
      ->check([&](const std::string& v) { int i = 0, n = 1; return parse_shard(v, i, n); })->capture_default_str();
  std::string name;
  app.add_option("--name", name, "the name this process's Status is published under ('status/NAME'; default 'live', a sharded "
                 "worker's 'live-I'): tell workers or stages apart in usolver-listen")
      ->check([](const std::string& v) {
        return v.empty() || v.size() > 64 || v.find_first_of(" /\t\n") != std::string::npos ? "expected 1-64 characters, no spaces or '/'"
                                                                                            : std::string();
      });
  app.add_flag("--out-connect", options.out_connect, "connect to --out (a usolver-proxy's worker side) instead of binding it");
  CurveFlags curve;
  curve.add_server_flags(app);
  add_duration_flag(app, duration_s);
  app.add_flag("--json", json, "at the end, print the run's summary (counters, latency, memory) as one JSON object on stdout");
  return tool_main(app, argc, argv, [&] {
    engine.online_calibration = !no_calibration;
    engine.refine_with_actor = !no_refine;
    parse_shard(shard, options.shard, options.shards);
    if (options.shards > 1) options.status_name = "live-" + std::to_string(options.shard);
    if (!name.empty()) options.status_name = name;
    if (!labels.empty()) options.labels = LabelMap::load(labels);
    options.security = curve.security();
    options.curve_clients_dir = curve.clients_dir;
    options.subject_timeout_ns = static_cast<std::uint64_t>(engine.subject_timeout_s * 1e9);
    for (const auto& a : actors) engine.actors.emplace_back(a.substr(0, a.find('=')), a.substr(a.find('=') + 1));
    auto solver = std::make_unique<PluginEngine>(engine);
    const auto info = solver->info();
    const auto skeleton = solver->skeleton("");
    spdlog::info("solver: {} ({}), {} joints, output profile {} ({}, {} up, {}-handed)", info.description,
                 info.model, skeleton.joint_names.size(), skeleton.profile, skeleton.length_unit,
                 skeleton.up_axis, skeleton.handedness);
    Pipeline pipeline(std::move(solver), options);
    pipeline.start();
    spdlog::info("listening on {} -> publishing {} {}{}{}", options.in_endpoint, options.out_connect ? "to" : "on", options.out_endpoint,
                 options.shards > 1 ? fmt::format(", worker {} of {} (status/{})", options.shard, options.shards, options.status_name) : "",
                 curve.key_file.empty() ? "" : ", CURVE with clients from " + curve.clients_dir);
    const auto start = monotonic_ns();
    auto last_check = start;
    auto before = pipeline.counters();
    while (!stop_requested() && !pipeline.failed()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const auto now = monotonic_ns();
      if (duration_s > 0 && static_cast<double>(now - start) / 1e9 >= duration_s) break;
      if (now - last_check >= 1'000'000'000) {
        const auto c = pipeline.counters();
        warn_if_falling_behind(c, before, info.solver);
        before = c;
        last_check = now;
      }
    }
    pipeline.stop();
    const auto c = pipeline.counters();
    const auto l = pipeline.latency_us();
    spdlog::info("frames in {}, poses out {}, dropped {}, skipped {}, rejected {}, duplicates {}, source restarts {}, "
                 "subjects refused {}, subjects dropped {}, solve failures {}, unknown labels {}, NaN markers {}; receive->publish p50 {:.0f} us, "
                 "p99 {:.0f} us, p99.9 {:.0f} us, max {:.0f} us",
                 c.frames_in, c.frames_out, c.dropped, c.skipped, c.rejected, c.duplicates, c.source_restarts,
                 c.subjects_refused, c.subjects_dropped, c.solve_failures, c.unknown_labels, c.non_finite, l.p50, l.p99, l.p999, l.max);
    if (json) {
      const nlohmann::json summary = {
          {"solver", info.solver}, {"model", info.model},
          {"frames_in", c.frames_in}, {"poses_out", c.frames_out}, {"skipped", c.skipped}, {"dropped", c.dropped},
          {"rejected", c.rejected}, {"duplicates", c.duplicates}, {"source_restarts", c.source_restarts}, {"subjects_refused", c.subjects_refused},
          {"subjects_dropped", c.subjects_dropped},
          {"solve_failures", c.solve_failures}, {"publish_failures", c.publish_failures},
          {"unknown_labels", c.unknown_labels}, {"duplicate_labels", c.duplicate_labels}, {"non_finite", c.non_finite},
          {"out_of_range", c.out_of_range},
          {"shard", options.shard}, {"shards", options.shards}, {"other_shards", c.other_shards},
          {"cpu_s", process_cpu_s()},
          {"latency_ms", latency_ms_json(l)},  // receive -> publish, in this process
          {"resident_memory_kb", proc_status_kb("VmRSS")}, {"peak_resident_memory_kb", proc_status_kb("VmHWM")},
          {"failed", pipeline.failed()}};
      std::printf("%s\n", summary.dump().c_str());
      std::fflush(stdout);
    }
    return pipeline.failed() ? exit_runtime : exit_ok;
  });
}
