#include "usolver/plugin/pipeline.hpp"

#include <concurrentqueue/blockingconcurrentqueue.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <zmq.hpp>

#include "usolver/plugin/marker_mapper.hpp"
#include "usolver/plugin/window_ring.hpp"
#include "usolver/transport/clock.hpp"
#include "usolver/transport/codec.hpp"
#include "usolver/transport/message_kind.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/transport/rate_limited_log.hpp"
#include "usolver/transport/subscriber.hpp"

namespace usolver {
namespace {

using std::chrono::milliseconds;

// A marker frame already mapped onto the solver's slots.
struct SlotFrame {
  std::string subject;
  FrameStamp stamp;
  std::vector<float> positions_mm;
  std::vector<std::uint8_t> observed;
};

template <typename T>
using Queue = moodycamel::BlockingConcurrentQueue<std::unique_ptr<T>>;

struct Counters {
  std::atomic<std::uint64_t> frames_in{0}, frames_out{0}, rejected{0}, duplicates{0}, dropped{0},
      skipped{0}, solve_failures{0}, publish_failures{0}, unknown_labels{0}, duplicate_labels{0},
      non_finite{0};
};

}  // namespace

struct Pipeline::Impl {
  std::unique_ptr<PoseSolver> solver;
  PipelineOptions options;
  zmq::context_t context{1};
  std::unique_ptr<Subscriber> subscriber;
  std::unique_ptr<Publisher> publisher;
  std::thread ingest, solve, publish;
  std::atomic<bool> stop_ingest{false}, stop_solve{false}, stop_publish{false}, failed{false};
  bool running = false;

  Queue<SlotFrame> to_solve, free_frames;
  Queue<PoseFrame> to_publish, free_poses;
  Counters counters;

  mutable std::mutex latency_mutex;
  std::vector<double> latencies_us;  // whole run, capped
  static constexpr std::size_t max_latency_samples = 4'000'000;

  Impl(std::unique_ptr<PoseSolver> s, PipelineOptions o) : solver(std::move(s)), options(std::move(o)) {
    const auto markers = solver->marker_slots().size();
    for (int i = 0; i < options.frames_in_flight; ++i) {
      auto f = std::make_unique<SlotFrame>();
      f->positions_mm.resize(markers * 3);
      f->observed.resize(markers);
      free_frames.enqueue(std::move(f));
    }
    for (int i = 0; i < 64; ++i) free_poses.enqueue(std::make_unique<PoseFrame>());
  }

  template <typename Body>
  void guarded(const char* name, Body body) {
    try {
      body();
    } catch (const std::exception& e) {
      spdlog::error("{} thread stopped: {}", name, e.what());
      failed = true;
    }
  }

  void run_ingest(Subscriber& sub) {
    RateLimitedLog bad_log;
    ReceivedMessage msg;
    MarkerFrame frame;
    std::map<std::string, MarkerMapper> mappers;
    while (!stop_ingest.load(std::memory_order_relaxed)) {
      if (!sub.receive(msg, milliseconds(20))) continue;
      const auto error = decode(msg.bytes(), frame);
      if (error != DecodeError::none) {
        ++counters.rejected;
        bad_log.warn(fmt::format("rejected a {}-byte message on topic '{}': {}", msg.payload.size(),
                                 msg.topic, to_string(error)));
        continue;
      }
      ++counters.frames_in;
      std::unique_ptr<SlotFrame> slot;
      if (!free_frames.try_dequeue(slot)) {  // solve stage is far behind: never queue unbounded
        ++counters.skipped;
        continue;
      }
      auto it = mappers.find(frame.subject);
      if (it == mappers.end()) it = mappers.emplace(frame.subject, MarkerMapper(solver->marker_slots())).first;
      const auto report = it->second.map(frame, slot->positions_mm.data(), slot->observed.data());
      for (const auto& label : it->second.take_new_unknown_labels())
        spdlog::info("subject '{}': ignoring marker label '{}' (not in the profile)", frame.subject, label);
      counters.unknown_labels += static_cast<std::uint64_t>(report.unknown);
      counters.duplicate_labels += static_cast<std::uint64_t>(report.duplicates);
      counters.non_finite += static_cast<std::uint64_t>(report.non_finite);
      if (report.duplicates || report.non_finite)
        bad_log.warn(fmt::format("subject '{}' frame {}: {} duplicate labels, {} NaN/infinite positions "
                                 "(treated as occluded)", frame.subject, frame.frame_number,
                                 report.duplicates, report.non_finite));
      slot->subject = frame.subject;
      slot->stamp = {frame.frame_number, frame.capture_time_ns, msg.receive_time_ns, frame.timecode};
      to_solve.enqueue(std::move(slot));
    }
  }

  struct SubjectState {
    WindowRing ring;
    int pending = 0;  // frames admitted since the last solve
  };

  void run_solve() {
    std::map<std::string, SubjectState> subjects;
    std::vector<std::unique_ptr<SlotFrame>> batch(64);
    const int t = solver->window_frames();
    const int m = static_cast<int>(solver->marker_slots().size());
    const int k = std::clamp(options.lookahead_frames, 0, t - 1);
    for (;;) {
      std::size_t n = to_solve.wait_dequeue_bulk_timed(batch.begin(), batch.size(), milliseconds(20));
      if (n == 0) {
        if (stop_solve.load()) break;
        continue;
      }
      // Latest wins: admit everything into the rings, then solve each subject's newest window once.
      for (std::size_t i = 0; i < n; ++i) {
        auto& f = batch[i];
        auto it = subjects.find(f->subject);
        if (it == subjects.end()) it = subjects.emplace(f->subject, SubjectState{WindowRing(t, m), 0}).first;
        const auto a = it->second.ring.push(f->stamp, f->positions_mm.data(), f->observed.data());
        if (a.kind == Admission::appended || a.kind == Admission::restarted) {
          counters.dropped += static_cast<std::uint64_t>(a.gap);
          ++it->second.pending;
        } else {
          ++counters.duplicates;
        }
        free_frames.enqueue(std::move(f));
      }
      for (auto& [name, state] : subjects) {
        if (state.pending == 0) continue;
        counters.skipped += static_cast<std::uint64_t>(state.pending - 1);
        state.pending = 0;
        if (state.ring.filled() <= k) continue;  // lookahead not yet available
        std::unique_ptr<PoseFrame> pose;
        if (!free_poses.try_dequeue(pose)) {
          ++counters.skipped;  // the publisher is stuck; drop rather than queue
          continue;
        }
        const int target = t - 1 - k;
        const auto& newest = state.ring.stamp(t - 1);
        const auto& own = state.ring.stamp(target);
        pose->solve_start_ns = wall_clock_ns();
        if (!solver->solve(state.ring.window(), target, *pose)) {
          ++counters.solve_failures;
          free_poses.enqueue(std::move(pose));
          continue;
        }
        pose->subject = name;
        pose->frame_number = own.frame_number;
        pose->timecode = own.timecode;
        pose->capture_time_ns = own.capture_time_ns ? own.capture_time_ns : newest.capture_time_ns;
        pose->receive_time_ns = newest.receive_time_ns;
        pose->lookahead_frames = static_cast<std::uint16_t>(k);
        to_publish.enqueue(std::move(pose));
      }
    }
  }

  SkeletonDefinition skeleton_for(const std::string& subject) const {
    SkeletonDefinition d = solver->skeleton();
    d.subject = subject;
    d.solver = solver->info().name;
    d.version = skeleton_version(d);
    return d;
  }

  void run_publish(Publisher& pub) {
    Encoder encoder;
    std::map<std::string, SkeletonDefinition> skeletons;
    RateLimitedLog send_log;
    auto send_skeletons = [&] {
      for (const auto& [subject, def] : skeletons)
        pub.send(topic(MessageKind::skeleton_definition, subject), encoder.encode(def));
    };
    std::vector<double> period_latency;
    std::uint64_t last_skeleton = monotonic_ns(), last_status = last_skeleton;
    std::uint64_t last_in = 0, last_out = 0;
    for (;;) {
      std::unique_ptr<PoseFrame> pose;
      if (to_publish.wait_dequeue_timed(pose, milliseconds(10))) {
        auto sk = skeletons.find(pose->subject);
        if (sk == skeletons.end()) {
          sk = skeletons.emplace(pose->subject, skeleton_for(pose->subject)).first;
          pub.send(topic(MessageKind::skeleton_definition, pose->subject), encoder.encode(sk->second));
        }
        pose->skeleton_version = sk->second.version;
        pose->publish_time_ns = wall_clock_ns();
        if (pub.send(topic(MessageKind::pose_frame, pose->subject), encoder.encode(*pose))) {
          ++counters.frames_out;
          const double us = static_cast<double>(pose->publish_time_ns - pose->receive_time_ns) / 1e3;
          period_latency.push_back(us);
          std::lock_guard<std::mutex> lock(latency_mutex);
          if (latencies_us.size() < max_latency_samples) latencies_us.push_back(us);
        } else {
          ++counters.publish_failures;
          send_log.warn("a subscriber is not keeping up: ZeroMQ refused a pose");
        }
        free_poses.enqueue(std::move(pose));
      } else if (stop_publish.load()) {
        break;
      }
      const auto now = monotonic_ns();
      if (pub.take_new_subscriptions() > 0 || now - last_skeleton >= options.skeleton_period_ns) {
        send_skeletons();  // late joiners get the hierarchy at once
        last_skeleton = now;
      }
      if (now - last_status >= options.status_period_ns) {
        const double seconds = static_cast<double>(now - last_status) / 1e9;
        const auto summary = summarize(std::move(period_latency));
        period_latency.clear();
        StatusReport s;
        s.time_ns = wall_clock_ns();
        s.solver = solver->info().name;
        s.model = solver->info().model;
        s.frames_in = counters.frames_in;
        s.frames_out = counters.frames_out;
        s.rate_in_hz = static_cast<float>((s.frames_in - last_in) / seconds);
        s.rate_out_hz = static_cast<float>((s.frames_out - last_out) / seconds);
        s.dropped = counters.dropped;
        s.skipped = counters.skipped;
        s.rejected = counters.rejected;
        s.duplicates = counters.duplicates;
        s.latency_p50_us = static_cast<float>(summary.p50);
        s.latency_p99_us = static_cast<float>(summary.p99);
        pub.send(topic(MessageKind::status, "live"), encoder.encode(s));
        last_in = s.frames_in;
        last_out = s.frames_out;
        last_status = now;
      }
    }
  }
};

Pipeline::Pipeline(std::unique_ptr<PoseSolver> solver, PipelineOptions options)
    : impl_(std::make_unique<Impl>(std::move(solver), std::move(options))) {}

Pipeline::~Pipeline() { stop(); }

void Pipeline::start() {
  auto& i = *impl_;
  if (i.running) return;
  // Sockets are made here so bind errors reach the caller, then each moves into its thread.
  auto pub = std::make_unique<Publisher>(i.context, i.options.out_endpoint);
  auto sub = std::make_unique<Subscriber>(i.context, i.options.in_endpoint,
                                          std::vector<std::string>{topic_prefix(MessageKind::marker_frame)});
  i.running = true;
  i.publish = std::thread([&i, p = std::move(pub)] { i.guarded("publish", [&] { i.run_publish(*p); }); });
  i.solve = std::thread([&i] { i.guarded("solve", [&] { i.run_solve(); }); });
  i.ingest = std::thread([&i, s = std::move(sub)] { i.guarded("ingest", [&] { i.run_ingest(*s); }); });
}

void Pipeline::stop() {
  auto& i = *impl_;
  if (!i.running) return;
  // Upstream first, so each stage drains what the previous one handed it.
  i.stop_ingest = true;
  i.ingest.join();
  i.stop_solve = true;
  i.solve.join();
  i.stop_publish = true;
  i.publish.join();
  i.running = false;
}

bool Pipeline::failed() const noexcept { return impl_->failed.load(); }

PipelineCounters Pipeline::counters() const noexcept {
  const auto& c = impl_->counters;
  return {c.frames_in, c.frames_out, c.rejected, c.duplicates, c.dropped, c.skipped,
          c.solve_failures, c.publish_failures, c.unknown_labels, c.duplicate_labels, c.non_finite};
}

LatencySummary Pipeline::latency_us() const {
  std::lock_guard<std::mutex> lock(impl_->latency_mutex);
  return summarize(impl_->latencies_us);
}

const SolverInfo& Pipeline::solver_info() const noexcept { return impl_->solver->info(); }

}  // namespace usolver
