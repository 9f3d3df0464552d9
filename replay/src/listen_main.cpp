// usolver-listen: the reference receiver; prints poses or a live status line and a summary.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "usolver/transport/clock.hpp"
#include "usolver/transport/codec.hpp"
#include "usolver/transport/latency_summary.hpp"
#include "usolver/transport/message_kind.hpp"
#include "usolver/transport/rate_limited_log.hpp"
#include "usolver/transport/subscriber.hpp"
#include "usolver/transport/tool_main.hpp"

namespace {
using namespace usolver;

struct SubjectTrack {
  std::int64_t last_frame = 0;
  bool any = false;
  SkeletonDefinition skeleton;
};

nlohmann::json latency_json(const LatencySummary& s) { return {{"p50", s.p50}, {"p99", s.p99}, {"max", s.max}}; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reference receiver: subscribes to poses, prints them or a live status, then a summary.",
               "usolver-listen"};
  std::string endpoint = "tcp://127.0.0.1:5551", subject;
  bool json = false, print_poses = false;
  std::uint64_t count = 0;
  double duration_s = 0, idle_s = 0;
  app.add_option("--from", endpoint, "endpoint to connect")->capture_default_str();
  app.add_option("--subject", subject, "only this subject (default: all)");
  app.add_flag("--json", json, "print the final summary as one JSON object on stdout");
  app.add_flag("--poses", print_poses, "print every pose (frame, joint, global position in mm)");
  app.add_option("--count", count, "stop after this many poses (0 = no limit)");
  app.add_option("--duration", duration_s, "stop after this many seconds (0 = until Ctrl-C)");
  app.add_option("--idle", idle_s, "stop once no pose arrived for this many seconds after a first one");
  return tool_main(app, argc, argv, [&] {
    zmq::context_t context(1);
    std::vector<std::string> topics;
    for (auto kind : {MessageKind::pose_frame, MessageKind::skeleton_definition, MessageKind::status})
      topics.push_back(subject.empty() ? topic_prefix(kind) : topic(kind, subject));
    Subscriber sub(context, endpoint, topics);
    ReceivedMessage msg;
    PoseFrame pose;
    SkeletonDefinition skeleton;
    StatusReport status;
    std::map<std::string, SubjectTrack> subjects;
    std::vector<double> pipeline_ms, end_to_end_ms;
    std::uint64_t frames = 0, dropped = 0, out_of_order = 0, rejected = 0, skeletons = 0, statuses = 0;
    std::uint64_t first_ns = 0, last_ns = 0, last_print = 0, window_frames = 0;
    RateLimitedLog bad_log;
    const bool live_line = !json && !print_poses;
    const bool tty = isatty(STDERR_FILENO);
    const auto start = monotonic_ns();
    while (!stop_requested()) {
      const auto now = monotonic_ns();
      if (duration_s > 0 && static_cast<double>(now - start) / 1e9 >= duration_s) break;
      if (idle_s > 0 && last_ns && static_cast<double>(now - last_ns) / 1e9 >= idle_s) break;
      if (live_line && now - last_print >= 1'000'000'000) {
        const auto recent = summarize(std::vector<double>(pipeline_ms.end() - std::min<std::size_t>(pipeline_ms.size(), window_frames), pipeline_ms.end()));
        std::fprintf(stderr, "%spose rate %6.1f Hz | frames %llu | dropped %llu | pipeline p50 %.3f ms p99 %.3f ms | solver %s%s",
                     tty ? "\r" : "", last_print ? static_cast<double>(window_frames) * 1e9 / static_cast<double>(now - last_print) : 0.0,
                     static_cast<unsigned long long>(frames), static_cast<unsigned long long>(dropped), recent.p50, recent.p99,
                     status.solver.empty() ? "?" : status.solver.c_str(), tty ? "   " : "\n");
        window_frames = 0;
        last_print = now;
      }
      if (!sub.receive(msg, std::chrono::milliseconds(20))) continue;
      switch (identify(msg.payload.data(), msg.payload.size())) {
        case MessageKind::pose_frame: {
          if (const auto e = decode(msg.bytes(), pose); e != DecodeError::none) {
            ++rejected;
            bad_log.warn(fmt::format("rejected a pose on '{}': {}", msg.topic, to_string(e)));
            break;
          }
          auto& track = subjects[pose.subject];
          if (track.any) {
            if (pose.frame_number > track.last_frame) dropped += static_cast<std::uint64_t>(pose.frame_number - track.last_frame - 1);
            else ++out_of_order;
          }
          track.any = true;
          track.last_frame = std::max(track.last_frame, pose.frame_number);
          ++frames;
          ++window_frames;
          last_ns = monotonic_ns();
          if (!first_ns) first_ns = last_ns;
          pipeline_ms.push_back(static_cast<double>(pose.publish_time_ns - pose.receive_time_ns) / 1e6);
          end_to_end_ms.push_back(static_cast<double>(msg.receive_time_ns) / 1e6 - static_cast<double>(pose.capture_time_ns) / 1e6);
          if (print_poses) {
            const auto& names = track.skeleton.joint_names;
            for (std::size_t j = 0; j < pose.joints.size(); ++j) {
              const auto& t = pose.joints[j].global_translation;
              std::printf("%s %lld %s %.1f %.1f %.1f\n", pose.subject.c_str(), static_cast<long long>(pose.frame_number),
                          j < names.size() ? names[j].c_str() : std::to_string(j).c_str(), t.x, t.y, t.z);
            }
          }
          break;
        }
        case MessageKind::skeleton_definition:
          if (decode(msg.bytes(), skeleton) == DecodeError::none) {
            ++skeletons;
            auto& track = subjects[skeleton.subject];
            if (track.skeleton.version != skeleton.version) {
              spdlog::info("skeleton '{}' version {:016x}: {} joints, solver {}", skeleton.subject, skeleton.version,
                           skeleton.joint_names.size(), skeleton.solver);
              track.skeleton = skeleton;
            }
          } else {
            ++rejected;
          }
          break;
        case MessageKind::status:
          if (decode(msg.bytes(), status) == DecodeError::none) ++statuses;
          else ++rejected;
          break;
        default:
          ++rejected;
          bad_log.warn(fmt::format("rejected a {}-byte message on '{}': not a usolver message", msg.payload.size(), msg.topic));
      }
      if (count && frames >= count) break;
    }
    if (live_line && tty) std::fprintf(stderr, "\n");
    const double span_s = frames > 1 ? static_cast<double>(last_ns - first_ns) / 1e9 : 0;
    const auto pl = summarize(pipeline_ms), e2e = summarize(end_to_end_ms);
    nlohmann::json names = nlohmann::json::array();
    for (const auto& [name, track] : subjects) names.push_back(name);
    nlohmann::json summary = {
        {"frames", frames},
        {"rate_hz", span_s > 0 ? static_cast<double>(frames - 1) / span_s : 0.0},
        {"dropped", dropped},
        {"out_of_order", out_of_order},
        {"rejected", rejected},
        {"skeleton_messages", skeletons},
        {"status_messages", statuses},
        {"subjects", names},
        {"solver", status.solver},
        {"pipeline_latency_ms", latency_json(pl)},
        {"end_to_end_latency_ms", latency_json(e2e)},
    };
    if (json) {
      std::printf("%s\n", summary.dump().c_str());
    } else {
      std::fprintf(stderr, "summary: %llu poses at %.1f Hz, %llu dropped, %llu rejected; pipeline latency p50 %.3f / p99 %.3f / max %.3f ms; end-to-end p50 %.3f / p99 %.3f / max %.3f ms\n",
                   static_cast<unsigned long long>(frames), summary["rate_hz"].get<double>(),
                   static_cast<unsigned long long>(dropped), static_cast<unsigned long long>(rejected),
                   pl.p50, pl.p99, pl.max, e2e.p50, e2e.p99, e2e.max);
    }
    return exit_ok;
  });
}
