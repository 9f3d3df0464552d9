// usolver-listen: the reference receiver, built on usolver::receiver; prints poses or a live
// status line, and a summary.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "usolver/receiver/receiver.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/latency_summary.hpp"
#include "usolver/core/printable.hpp"
#include "usolver/tools/curve_flags.hpp"
#include "usolver/tools/stop_flags.hpp"
#include "usolver/tools/tool_main.hpp"

namespace {
using namespace usolver;

nlohmann::json latency_json(const LatencySummary& s) {
  return {{"p50", s.p50}, {"p99", s.p99}, {"p999", s.p999}, {"max", s.max}};
}

// The latest `n` samples' summary, for the live line.
LatencySummary recent(const std::vector<double>& samples, std::size_t n) {
  return summarize({samples.end() - static_cast<std::ptrdiff_t>(std::min(n, samples.size())), samples.end()});
}

// Every publisher's newest Status summed: one usolver-live, or its sharded workers behind a proxy.
struct PublisherTotals {
  std::uint64_t frames_in = 0, skipped = 0, refused = 0, subjects_dropped = 0;
  std::vector<usolver::CalibrationReport> calibrations;
  std::vector<std::string> names;
  std::string solver;
  std::vector<std::string> silent_sources;  // capture systems a publisher hears nothing from: "URL (silent 3.2 s)"
};

PublisherTotals publisher_totals(const usolver::Receiver& receiver) {
  PublisherTotals t;
  for (const auto& [name, s] : receiver.statuses()) {
    t.frames_in += s.frames_in;
    t.skipped += s.skipped;
    t.refused += s.refused;
    t.subjects_dropped += s.subjects_dropped;
    t.calibrations.insert(t.calibrations.end(), s.calibrations.begin(), s.calibrations.end());
    t.names.push_back(name);
    t.solver = s.solver;
    if (!s.source_state.empty() && s.source_state != "streaming")
      t.silent_sources.push_back(s.source + " (" + s.source_state +
                                 (s.source_state == "silent" ? fmt::format(" {:.1f} s", static_cast<double>(s.source_silent_ms) / 1e3) : "") + ")");
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reference receiver: subscribes to poses, prints them or a live status, then a summary.",
               "usolver-listen"};
  ReceiverOptions options;
  bool json = false, print_poses = false;
  std::uint64_t count = 0;
  double duration_s = 0, idle_s = 0;
  app.add_option("--from", options.endpoint, "endpoint to connect")->capture_default_str();
  app.add_option("--subject", options.subject, "only this subject (default: all)");
  app.add_flag("--json", json, "print the final summary as one JSON object on stdout");
  app.add_flag("--poses", print_poses, "print every pose (subject, frame, joint, global position in the profile's unit)");
  add_count_and_idle_flags(app, count, idle_s, "poses");
  add_duration_flag(app, duration_s);
  CurveFlags curve;
  curve.add_client_flags(app);
  return tool_main(app, argc, argv, [&] {
    if (const auto security = curve.security(); security.role == SocketSecurity::Role::curve_client) {
      options.curve_server_key = security.server_public_key;
      options.curve_public_key = security.own.public_key;
      options.curve_secret_key = security.own.secret_key;
    }
    Receiver receiver(options);
    const auto& c = receiver.counters();
    std::uint64_t first_ns = 0, last_ns = 0, last_print = 0, printed_poses = 0;
    const bool live_line = !json && !print_poses;
    const bool tty = isatty(STDERR_FILENO);
    const auto start = monotonic_ns();
    std::map<std::string, std::uint64_t> versions;  // the skeleton version last seen per subject
    while (!stop_requested()) {
      const auto now = monotonic_ns();
      if (duration_s > 0 && static_cast<double>(now - start) / 1e9 >= duration_s) break;
      if (idle_s > 0 && last_ns && static_cast<double>(now - last_ns) / 1e9 >= idle_s) break;
      if (live_line && now - last_print >= 1'000'000'000) {
        const auto window = c.poses - printed_poses;
        const auto l = recent(receiver.pipeline_latency_ms(), window);
        const auto status = publisher_totals(receiver);
        // The publishers' own count of frames they could not solve in time.
        std::string behind = status.skipped
            ? " | solver behind: " + std::to_string(status.skipped) + " of " + std::to_string(status.frames_in) + " skipped"
            : "";
        if (status.refused) behind += " | refused " + std::to_string(status.refused) + " (limits)";
        if (status.names.size() > 1) behind += " | " + std::to_string(status.names.size()) + " workers";
        for (const auto& s : status.silent_sources) behind += " | capture " + s;
        for (const auto& cal : status.calibrations)
            behind += " | " + cal.subject + ": " + cal.state +
                      (cal.updates ? " (" + std::to_string(cal.updates) + "x, " + std::to_string(static_cast<int>(cal.rms_mm + 0.5f)) + " mm)" : "");
        std::fprintf(stderr, "%spose rate %6.1f Hz | frames %llu | dropped %llu | pipeline p50 %.3f ms p99 %.3f ms | solver %s%s%s",
                     tty ? "\r" : "", last_print ? static_cast<double>(window) * 1e9 / static_cast<double>(now - last_print) : 0.0,
                     static_cast<unsigned long long>(c.poses), static_cast<unsigned long long>(c.dropped), l.p50, l.p99,
                     status.names.empty() ? "?" : status.solver.c_str(), behind.c_str(), tty ? "   " : "\n");
        printed_poses = c.poses;
        last_print = now;
      }
      const auto refused = c.refused_handshakes, duplicates = c.duplicate_publishers;
      const auto event = receiver.poll(std::chrono::milliseconds(20));
      if (c.duplicate_publishers != duplicates && (duplicates == 0 || c.duplicate_publishers % 100 == 0))
        spdlog::error("two publishers send status/{}: a second usolver-live serves a shard (or a name) that is already served; "
                      "their poses of the same subjects interleave. Stop one, or give each worker its own --shard I/N",
                      receiver.duplicate_publisher());
      if (c.refused_handshakes != refused && (c.refused_handshakes == 1 || c.refused_handshakes % 60 == 0))
        spdlog::warn("the CURVE handshake with {} failed ({} so far): is this receiver's key among the server's clients, and "
                     "--curve-server that server's key? Retrying every second", options.endpoint, c.refused_handshakes);
      switch (event) {
        case ReceiverEvent::pose: {
          last_ns = monotonic_ns();
          if (!first_ns) first_ns = last_ns;
          if (!print_poses) break;
          const auto& subject = receiver.last_subject();
          const auto& pose = *receiver.latest_pose(subject);
          const auto* skeleton = receiver.skeleton(subject);
          for (std::size_t j = 0; j < pose.joints.size(); ++j) {
            const auto& t = pose.joints[j].global_translation;
            const bool named = skeleton && skeleton->version == pose.skeleton_version && j < skeleton->joint_names.size();
            std::printf("%s %lld %s %.1f %.1f %.1f\n", subject.c_str(), static_cast<long long>(pose.frame_number),
                        named ? skeleton->joint_names[j].c_str() : std::to_string(j).c_str(), t.x, t.y, t.z);
          }
          break;
        }
        case ReceiverEvent::skeleton: {  // re-sent every second; a new version is worth a line
          const auto* s = receiver.skeleton(receiver.last_subject());
          auto& known = versions[s->subject];
          if (known != s->version) spdlog::info("skeleton of '{}': version {:016x}", printable(s->subject), s->version);
          known = s->version;
          break;
        }
        case ReceiverEvent::publisher_restarted:
          spdlog::info("the publisher restarted; receiving from the new run");
          break;
        default:
          break;
      }
      if (count && c.poses >= count) break;
    }
    if (live_line && tty) std::fprintf(stderr, "\n");
    const double span_s = c.poses > 1 ? static_cast<double>(last_ns - first_ns) / 1e9 : 0;
    const auto pl = summarize(receiver.pipeline_latency_ms()), e2e = summarize(receiver.end_to_end_latency_ms());
    nlohmann::json skeletons = nlohmann::json::object();
    for (const auto& subject : receiver.subjects())
      if (const auto* s = receiver.skeleton(subject))
        skeletons[subject] = {{"joints", s->joint_names.size()}, {"profile", s->profile}, {"length_unit", s->length_unit},
                              {"up_axis", s->up_axis}, {"handedness", s->handedness}, {"version", s->version}};
    const auto status = publisher_totals(receiver);
    nlohmann::json calibrations = nlohmann::json::object();  // per subject, as the publishers' newest Status says
    for (const auto& cal : status.calibrations)
        calibrations[cal.subject] = {{"state", cal.state}, {"updates", cal.updates}, {"rms_mm", cal.rms_mm},
                                     {"skeleton_version", cal.skeleton_version}, {"reason", cal.reason}};
    nlohmann::json summary = {
        {"frames", c.poses},
        {"rate_hz", span_s > 0 ? static_cast<double>(c.poses - 1) / span_s : 0.0},
        {"dropped", c.dropped},
        {"out_of_order", c.repeated},
        {"source_restarts", c.source_restarts},
        {"implausible_times", c.implausible_times},
        {"stale", c.stale},  // poses over a second old on arrival, not counted as frames
        {"rejected", c.rejected},
        {"skeleton_updates", c.skeleton_updates},
        {"poses_without_skeleton", c.poses_without_skeleton},
        {"publisher_restarts", c.publisher_restarts},
        {"duplicate_publishers", c.duplicate_publishers},  // Status from two publishers under one name
        {"refused_handshakes", c.refused_handshakes},
        {"publisher_skipped", status.skipped},  // frames the solvers could not keep up with
        {"publisher_refused", status.refused},  // frames past the publishers' limits
        {"publisher_subjects_dropped", status.subjects_dropped},  // subjects silent past the timeout
        {"publishers", status.names},           // "live", or one "live-I" per sharded worker
        {"silent_sources", status.silent_sources},  // capture systems not streaming at the end: "URL (silent 3.2 s)"
        {"subjects", receiver.subjects()},
        {"skeletons", skeletons},
        {"calibrations", calibrations},
        {"solver", status.solver},
        {"pipeline_latency_ms", latency_json(pl)},
        {"end_to_end_latency_ms", latency_json(e2e)},
        {"waiting_latency_ms", latency_json(summarize(receiver.waiting_latency_ms()))},
        {"solving_latency_ms", latency_json(summarize(receiver.solving_latency_ms()))},
    };
    if (json) {
      std::printf("%s\n", summary.dump().c_str());
    } else {
      std::fprintf(stderr, "summary: %llu poses at %.1f Hz, %llu dropped, %llu rejected; pipeline latency p50 %.3f / p99 %.3f / max %.3f ms; end-to-end p50 %.3f / p99 %.3f / max %.3f ms\n",
                   static_cast<unsigned long long>(c.poses), summary["rate_hz"].get<double>(),
                   static_cast<unsigned long long>(c.dropped), static_cast<unsigned long long>(c.rejected),
                   pl.p50, pl.p99, pl.max, e2e.p50, e2e.p99, e2e.max);
    }
    return exit_ok;
  });
}
