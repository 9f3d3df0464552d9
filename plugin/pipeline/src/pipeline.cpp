#include "usolver/plugin/pipeline.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <map>
#include <mutex>
#include <thread>
#include <zmq.hpp>

#include "usolver/core/clock.hpp"
#include "usolver/core/printable.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/core/latency_histogram.hpp"
#include "usolver/wire/message_kind.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/core/rate_limited_log.hpp"
#include "usolver/core/subject_shard.hpp"
#include "usolver/transport/subscriber.hpp"
#include "usolver/transport/zap_authenticator.hpp"

namespace usolver {

using std::chrono::milliseconds;

namespace {

constexpr std::uint64_t join_resend_ns = 1'000'000'000;  // skeleton broadcasts, joiners' included: at most one a second

// Why a well-formed MarkerFrame is still not admitted, or "": the message is exactly topic and
// payload, the subject has a name, and the topic is that subject's (a payload never silently
// overrides the topic its subscribers filtered on).
std::string admission_problem(const ReceivedMessage& msg, const MarkerFrame& frame) {
  if (msg.parts != 2) return "expected 2 message parts (topic, payload), got " + std::to_string(msg.parts);
  if (frame.subject.empty()) return "the frame's subject is empty";
  if (msg.topic != topic(MessageKind::marker_frame, frame.subject))
    return "expected topic '" + topic(MessageKind::marker_frame, frame.subject) + "' for subject '" + frame.subject + "'";
  return {};
}

}  // namespace

struct Pipeline::Impl {
  std::unique_ptr<Engine> engine;
  PipelineOptions options;
  zmq::context_t context{1};
  std::unique_ptr<ZapAuthenticator> authenticator;  // after the context: destroyed before it
  std::thread ingest, publish;
  std::atomic<bool> stop_ingest{false}, stop_publish{false}, failed{false};
  bool running = false;
  std::atomic<std::uint64_t> rejected{0}, published{0}, publish_failures{0}, other_shards{0};
  std::unique_ptr<CaptureSource> capture;  // natnet:// or qtm://: read by the ingest thread, counted by all

  mutable std::mutex latency_mutex;
  LatencyHistogram latencies_us;  // the whole run, in constant memory

  Impl(std::unique_ptr<Engine> e, PipelineOptions o) : engine(std::move(e)), options(std::move(o)) {}

  // Moves when a CURVE client key leaves the admitted directory (0 without CURVE).
  std::uint64_t revocations_now() const noexcept { return authenticator ? authenticator->revocations() : 0; }

  template <typename Body>
  void guarded(const char* name, Body body) {
    try {
      body();
    } catch (const std::exception& e) {
      spdlog::error("{} thread stopped: {}", name, e.what());
      failed = true;
    }
  }

  // A frame another worker solves, told by its topic before any decoding. A topic that is not
  // a MarkerFrame's goes on to be decoded and refused.
  bool for_another_shard(const ReceivedMessage& msg, const std::string& prefix) const {
    if (options.shards < 2 || msg.topic.compare(0, prefix.size(), prefix) != 0) return false;
    return subject_shard(std::string_view(msg.topic).substr(prefix.size()), options.shards) != options.shard;
  }

  void run_ingest(Subscriber& sub) {
    RateLimitedLog bad_log;
    ReceivedMessage msg;
    MarkerFrame frame;
    const std::string prefix = topic_prefix(MessageKind::marker_frame);
    std::uint64_t refused_handshakes = 0, revocations = revocations_now();
    while (!stop_ingest.load(std::memory_order_relaxed)) {
      if (revocations_now() != revocations) {  // a source's key was revoked: only the admitted ones come back
        revocations = revocations_now();
        sub.reconnect();
      }
      const bool got = sub.receive(msg, milliseconds(20));
      if (sub.refused_handshakes() != refused_handshakes) {
        refused_handshakes = sub.refused_handshakes();
        bad_log.warn(fmt::format("the CURVE handshake with the capture source at {} failed ({} so far; is its key in the "
                                 "client directory, and does it trust this server's key?); retrying every second",
                                 options.in_endpoint, refused_handshakes));
      }
      if (!got) continue;
      if (for_another_shard(msg, prefix)) {
        ++other_shards;
        continue;
      }
      const auto error = decode(msg.bytes(), frame);
      const auto problem = error != DecodeError::none ? std::string(to_string(error)) : admission_problem(msg, frame);
      if (!problem.empty()) {
        ++rejected;
        bad_log.warn(fmt::format("rejected a {}-byte message on topic '{}': {}", msg.payload.size(),
                                 printable(msg.topic), problem));
        continue;
      }
      if (options.labels) options.labels->apply(frame);
      engine->push(frame, msg.receive_time_ns);
    }
  }

  // A capture system's own protocol: its client decodes, answers and reconnects; frames go to the
  // engine as they come, one per subject.
  void run_capture_ingest(CaptureSource& source) {
    std::vector<MarkerFrame> frames;
    while (!stop_ingest.load(std::memory_order_relaxed)) {
      frames.clear();
      source.poll(frames, milliseconds(20));
      for (auto& f : frames) {
        if (options.shards > 1 && subject_shard(f.subject, options.shards) != options.shard) {
          ++other_shards;
          continue;
        }
        if (options.labels) options.labels->apply(f);
        engine->push(f, f.capture_time_ns);
      }
    }
  }

  CaptureCounters capture_counters() const noexcept { return capture ? capture->counters() : CaptureCounters{}; }

  // The totals from the engine's and the capture source's counters, read once by the caller.
  // Poses solved but never taken by the publish thread count as skipped: every frame is accounted.
  PipelineCounters totals(const EngineCounters& c, const CaptureCounters& cc) const noexcept {
    PipelineCounters p;
#define USOLVER_PIPELINE_COPY_COUNTER(name) p.name = c.name;
    USOLVER_PIPELINE_ENGINE_COUNTERS(USOLVER_PIPELINE_COPY_COUNTER)
#undef USOLVER_PIPELINE_COPY_COUNTER
    p.frames_out = published;
    p.rejected = rejected + c.rejected + cc.malformed;
    p.skipped = c.skipped + c.poses_unread;
    p.publish_failures = publish_failures;
    p.other_shards = other_shards;
    return p;
  }

  void run_publish(Publisher& pub) {
    Encoder encoder;
    // Each subject published: its skeleton, the engine's version of it that was fetched, its last pose.
    struct Published {
      SkeletonDefinition skeleton;
      std::uint64_t engine_version = 0, last_pose_ns = 0;
    };
    std::map<std::string, Published> subjects;
    RateLimitedLog send_log;
    auto send_skeletons = [&] {
      for (const auto& [subject, p] : subjects)
        pub.send(topic(MessageKind::skeleton_definition, subject), encoder.encode(p.skeleton));
    };
    auto forget_silent = [&](std::uint64_t now) {
      if (options.subject_timeout_ns == 0) return;
      for (auto it = subjects.begin(); it != subjects.end();)
        it = now - it->second.last_pose_ns >= options.subject_timeout_ns ? subjects.erase(it) : std::next(it);
    };
    std::vector<double> period_latency;
    std::uint64_t last_skeleton = monotonic_ns(), last_status = last_skeleton;
    std::uint64_t last_in = 0, last_out = 0;
    const auto started_ns = wall_clock_ns();
    std::uint64_t revocations = revocations_now();
    bool join_pending = false;
    PoseFrame pose;
    for (;;) {
      if (revocations_now() != revocations) {  // a receiver's key was revoked: cut every session, the admitted return
        revocations = revocations_now();
        if (!options.out_connect) pub.reopen();
      }
      if (engine->take_next(pose, milliseconds(10))) {
        // A new subject, or a new actor for one (the engine's version of its skeleton moved on):
        // the hierarchy first.
        auto sk = subjects.find(pose.subject);
        if (sk == subjects.end() || sk->second.engine_version != pose.skeleton_version) {
          sk = subjects.insert_or_assign(pose.subject, Published{engine->skeleton(pose.subject), pose.skeleton_version, 0}).first;
          pub.send(topic(MessageKind::skeleton_definition, pose.subject), encoder.encode(sk->second.skeleton));
        }
        sk->second.last_pose_ns = monotonic_ns();
        pose.skeleton_version = sk->second.skeleton.version;
        pose.publish_time_ns = wall_clock_ns();
        if (pub.send(topic(MessageKind::pose_frame, pose.subject), encoder.encode(pose))) {
          ++published;
          const double us = static_cast<double>(pose.publish_time_ns - pose.receive_time_ns) / 1e3;
          period_latency.push_back(us);
          std::lock_guard<std::mutex> lock(latency_mutex);
          latencies_us.add(us);
        } else {
          ++publish_failures;
          send_log.warn("a subscriber is not keeping up: ZeroMQ refused a pose");
        }
      } else if (stop_publish.load()) {
        break;
      }
      const auto now = monotonic_ns();
      // Late joiners get the hierarchy soon, but joins only bring the next broadcast forward: a
      // peer connecting and leaving in a loop cannot multiply every receiver's skeleton traffic.
      if (pub.take_new_subscriptions() > 0) join_pending = true;
      if ((join_pending && now - last_skeleton >= join_resend_ns) || now - last_skeleton >= options.skeleton_period_ns) {
        forget_silent(now);
        send_skeletons();
        last_skeleton = now;
        join_pending = false;
      }
      if (now - last_status >= options.status_period_ns) {
        const double seconds = static_cast<double>(now - last_status) / 1e9;
        const auto summary = summarize(std::move(period_latency));
        period_latency.clear();
        const auto cc = capture_counters();
        const PipelineCounters c = totals(engine->counters(), cc);
        StatusReport s;
        s.time_ns = wall_clock_ns();
        s.started_ns = started_ns;
        s.solver = engine->info().solver;
        s.model = engine->info().model;
        s.frames_in = c.frames_in;
        s.frames_out = c.frames_out;
        s.rate_in_hz = static_cast<float>((s.frames_in - last_in) / seconds);
        s.rate_out_hz = static_cast<float>((s.frames_out - last_out) / seconds);
        s.dropped = c.dropped;
        s.skipped = c.skipped;
        s.rejected = c.rejected;
        s.duplicates = c.duplicates;
        s.source_restarts = c.source_restarts;
        s.refused = c.subjects_refused;
        s.subjects_dropped = c.subjects_dropped;
        s.source = options.in_endpoint;
        if (capture) {
          s.source_state = std::string(to_string(capture->state()));
          s.source_silent_ms = capture->silent_ms();
          s.source_packets = cc.packets;
          s.source_malformed = cc.malformed;
        }
        s.latency_p50_us = static_cast<float>(summary.p50);
        s.latency_p99_us = static_cast<float>(summary.p99);
        for (const auto& [subject, p] : subjects) {
          const SubjectCalibration c = engine->calibration(subject);
          s.calibrations.push_back({subject, to_string(c.state), c.updates, c.rms_mm, p.skeleton.version, c.reason});
        }
        pub.send(topic(MessageKind::status, options.status_name), encoder.encode(s));
        last_in = s.frames_in;
        last_out = s.frames_out;
        last_status = now;
      }
    }
  }
};

Pipeline::Pipeline(std::unique_ptr<Engine> engine, PipelineOptions options)
    : impl_(std::make_unique<Impl>(std::move(engine), std::move(options))) {}

Pipeline::~Pipeline() { stop(); }

void Pipeline::start() {
  auto& i = *impl_;
  if (i.running) return;
  // Sockets are made here so bind errors reach the caller, then each moves into its thread. The
  // authenticator comes first: no handshake may happen without it.
  if (i.options.security.role == SocketSecurity::Role::curve_server && !i.authenticator)
    i.authenticator = std::make_unique<ZapAuthenticator>(i.context, i.options.curve_clients_dir);
  // A worker's link to its proxy stays plain: the proxy guards the receivers' side.
  auto pub = i.options.out_connect
                 ? std::make_unique<Publisher>(i.context, i.options.out_endpoint, SocketSecurity{}, Publisher::Attach::connect)
                 : std::make_unique<Publisher>(i.context, i.options.out_endpoint, i.options.security);
  std::unique_ptr<Subscriber> sub;
  if (is_capture_url(i.options.in_endpoint)) i.capture = open_capture_source(i.options.in_endpoint, i.options.capture);
  else sub = std::make_unique<Subscriber>(i.context, i.options.in_endpoint,
                                          std::vector<std::string>{topic_prefix(MessageKind::marker_frame)}, i.options.security);
  i.running = true;
  i.publish = std::thread([&i, p = std::move(pub)] { i.guarded("publish", [&] { i.run_publish(*p); }); });
  if (sub) i.ingest = std::thread([&i, s = std::move(sub)] { i.guarded("ingest", [&] { i.run_ingest(*s); }); });
  else i.ingest = std::thread([&i] { i.guarded("ingest", [&] { i.run_capture_ingest(*i.capture); }); });
}

void Pipeline::stop() {
  auto& i = *impl_;
  if (!i.running) return;
  // Upstream first, so each stage drains what the previous one handed it.
  i.stop_ingest = true;
  i.ingest.join();
  i.engine->flush();
  i.stop_publish = true;
  i.publish.join();
  i.running = false;
}

bool Pipeline::failed() const noexcept { return impl_->failed.load() || impl_->engine->failed(); }

PipelineCounters Pipeline::counters() const noexcept {
  return impl_->totals(impl_->engine->counters(), impl_->capture_counters());
}

LatencySummary Pipeline::latency_us() const {
  std::lock_guard<std::mutex> lock(impl_->latency_mutex);
  return impl_->latencies_us.summary();
}

const EngineInfo& Pipeline::info() const noexcept { return impl_->engine->info(); }

}  // namespace usolver
