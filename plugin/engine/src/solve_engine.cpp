#include "usolver/plugin/solve_engine.hpp"

#include <concurrentqueue/blockingconcurrentqueue.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <utility>

#include "usolver/fit/actor_plausibility.hpp"
#include "usolver/plugin/marker_mapper.hpp"
#include "usolver/plugin/rigid_output.hpp"
#include "usolver/plugin/skeleton_bones.hpp"
#include "usolver/plugin/window_ring.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/core/printable.hpp"
#include "usolver/core/rate_limited_log.hpp"

namespace usolver {
namespace {

using std::chrono::milliseconds;

constexpr std::uint64_t sweep_every_ns = 250'000'000;  // how often push() looks for silent subjects

// A marker frame already mapped onto the solver's slots, or a subject's farewell.
struct SlotFrame {
  std::string subject;
  bool farewell = false;  // the subject went silent: the solve thread forgets it (after its frames)
  std::uint64_t skipped_before = 0;  // this subject's frames push() skipped just before this one (counted there)
  FrameStamp stamp;
  std::vector<float> positions_mm;
  std::vector<std::uint8_t> observed;
};

struct Counters {
#define USOLVER_ATOMIC_COUNTER(name, c_name, meaning) std::atomic<std::uint64_t> name{0};
  USOLVER_ENGINE_COUNTERS(USOLVER_ATOMIC_COUNTER)
#undef USOLVER_ATOMIC_COUNTER
  EngineCounters snapshot() const {
    EngineCounters out;
#define USOLVER_LOAD_COUNTER(name, c_name, meaning) out.name = name.load();
    USOLVER_ENGINE_COUNTERS(USOLVER_LOAD_COUNTER)
#undef USOLVER_LOAD_COUNTER
    return out;
  }
};

struct SubjectState {
  WindowRing ring;
  int pending = 0;                      // frames admitted since the last solve (window solvers)
  std::unique_ptr<SolverStream> stream;  // streaming solvers: fed every frame
  std::uint64_t skeleton_version = 0;   // of the skeleton its poses index into
  std::unique_ptr<RigidOutput> rigid;   // its poses made FK on that skeleton's bones (null: the solver's are)
};

}  // namespace

struct SolveEngine::Impl {
  std::unique_ptr<PoseSolver> solver;
  EngineOptions options;
  ProfileConverter converter;
  EngineInfo info;
  Counters counters;

  // push() side, one thread: each subject's label map and when it last sent a frame (monotonic).
  struct PushedSubject {
    MarkerMapper mapper;
    std::uint64_t last_ns = 0;
    std::uint64_t skipped = 0;  // frames skipped since its last queued one
  };
  std::map<std::string, PushedSubject> mappers;
  std::uint64_t last_sweep_ns = 0;
  RateLimitedLog bad_log, unknown_log, subject_log;
  std::atomic<std::uint64_t> frames_queued{0};  // handed to the solve thread
  std::atomic<std::uint64_t> frames_done{0};    // admitted (or refused) by it

  moodycamel::BlockingConcurrentQueue<std::unique_ptr<SlotFrame>> to_solve, free_frames;

  // Solved poses, oldest first; pool recycles their buffers.
  std::mutex poses_mutex;
  std::condition_variable poses_ready;
  std::deque<std::unique_ptr<PoseFrame>> poses, pool;

  std::atomic<bool> stopping{false}, solve_running{true}, solve_failed{false};
  std::thread solve_thread;
  const bool streaming;                     // the solver solves each frame as it arrives
  std::vector<float> empty_positions;       // a missing source frame, fed to streams
  std::vector<std::uint8_t> empty_observed;

  std::unique_ptr<OnlineCalibration> calibration;  // null when off
  std::mutex actors_mutex;                          // set_actor -> the solve thread
  std::map<std::string, fit::Actor> new_actors;
  std::atomic<bool> have_new_actors{false};
  mutable std::mutex skeletons_mutex;
  std::map<std::string, SkeletonDefinition> skeletons;  // subjects with an actor: their own

  // A skeleton in the output profile, stamped for `name`: subject, solver, version.
  SkeletonDefinition stamped(SkeletonDefinition d, const std::string& name) const {
    d.subject = name;
    d.solver = solver->info().name;
    d.version = skeleton_version(d);
    return d;
  }

  // The solver's own skeleton, for a subject without an actor.
  SkeletonDefinition default_skeleton(const std::string& name) const { return stamped(converter.skeleton(), name); }

  // The solver's raw skeleton with the actor's bones.
  SkeletonDefinition raw_with(const fit::Actor& actor) const {
    SkeletonDefinition raw = solver->skeleton();
    for (std::size_t j = 1; j < raw.rest_offsets.size() && j < actor.body.bone_mm.size(); ++j) {
      const auto& b = actor.body.bone_mm[j];
      raw.rest_offsets[j] = {static_cast<float>(b.x()), static_cast<float>(b.y()), static_cast<float>(b.z())};
    }
    return raw;
  }

  // What makes a subject's poses FK on `raw`'s bones, refined on `actor`'s markers when given and
  // in the solver's slots; none for a solver whose poses already are FK.
  std::unique_ptr<RigidOutput> rigid_output(const SkeletonDefinition& raw, const fit::Actor* actor = nullptr) const {
    if (solver->publishes_rigid_pose()) return nullptr;
    if (actor && options.refine_with_actor && actor->markers == solver->marker_slots() &&
        actor->body.markers() == static_cast<int>(actor->markers.size()))
      return std::make_unique<RigidOutput>(raw, actor->body);
    return std::make_unique<RigidOutput>(raw);
  }

  // A new actor for `name`: its stream solves with it where it can, its skeleton carries its bones.
  void apply_actor(const std::string& name, SubjectState& state, const fit::Actor& actor) {
    if (streaming) {
      if (!state.stream) state.stream = solver->open_stream();
      try {
        state.stream->use_actor(actor);
      } catch (const std::exception& e) {
        spdlog::warn("subject '{}': actor not used: {}", printable(name), e.what());
        return;
      }
    }
    const SkeletonDefinition raw = raw_with(actor);
    state.rigid = rigid_output(raw, &actor);
    SkeletonDefinition d = stamped(ProfileConverter(options.profile, raw).skeleton(), name);
    state.skeleton_version = d.version;
    std::lock_guard<std::mutex> lock(skeletons_mutex);
    skeletons[name] = std::move(d);
  }

  void start_calibration() {
    if (!options.online_calibration && options.actors.empty()) return;
    try {
      const motion::MarkerLayout layout = motion::load_marker_layout(motion::default_marker_layout_path());
      if (layout.names() != solver->marker_slots()) {
        spdlog::info("online calibration off: the {} solver's markers are not the {} layout's", info.solver, layout.name);
        return;
      }
      const SkeletonDefinition& raw = solver->skeleton();
      OnlineCalibrationOptions calibration_options = options.calibration;
      if (!calibration_options.proportions) {
        try {  // without them it calibrates on the template's bones, as before the proportions
          const fit::SkeletonSamples skeletons = fit::load_skeleton_samples(fit::default_skeleton_samples_path());
          if (skeletons.joints == raw.joint_names) calibration_options.proportions = fit::learn_proportions(skeletons);
        } catch (const BadInputError& e) {
          spdlog::warn("online calibration on the template's bones: {}", e.what());
        }
      }
      calibration = std::make_unique<OnlineCalibration>(fit::template_body(raw.joint_names, parents_of(raw), fit::flattened(bones_of(raw)), layout), raw.joint_names,
                                                        layout.skeleton, layout, std::move(calibration_options));
    } catch (const std::exception& e) {
      spdlog::warn("online calibration off: {}", e.what());
    }
  }

  Impl(std::unique_ptr<PoseSolver> s, EngineOptions o)
      : solver(std::move(s)),
        options(o),
        converter(o.profile, solver->skeleton()),
        info{solver->info().name, solver->info().model, solver->info().description},
        streaming(solver->open_stream() != nullptr) {
    const auto markers = solver->marker_slots().size();
    empty_positions.assign(markers * 3, 0.f);
    empty_observed.assign(markers, 0);
    if (streaming && options.lookahead_frames > 0) {
      spdlog::warn("lookahead of {} frames ignored: the {} solver is causal and solves every frame as it arrives",
                   options.lookahead_frames, info.solver);
      options.lookahead_frames = 0;
    }
    for (int i = 0; i < std::max(1, options.frames_in_flight); ++i) {
      auto f = std::make_unique<SlotFrame>();
      f->positions_mm.resize(markers * 3);
      f->observed.resize(markers);
      free_frames.enqueue(std::move(f));
    }
    options.poses_queued = std::max(1, options.poses_queued);
    options.max_subjects = std::max(1, options.max_subjects);
    for (int i = 0; i < options.poses_queued + 1; ++i) pool.push_back(std::make_unique<PoseFrame>());
    start_calibration();
  }

  // Drops the subjects silent for the timeout: their slots are free, and a farewell after their
  // last frame tells the solve thread to forget them.
  void drop_silent_subjects(std::uint64_t now_ns) {
    last_sweep_ns = now_ns;
    if (options.subject_timeout_s <= 0) return;
    const auto timeout_ns = static_cast<std::uint64_t>(options.subject_timeout_s * 1e9);
    for (auto it = mappers.begin(); it != mappers.end();) {
      if (now_ns - it->second.last_ns < timeout_ns) {
        ++it;
        continue;
      }
      spdlog::info("subject '{}': no frame for {:g} s, dropped (its slot is free; it starts over if it returns)",
                   printable(it->first), options.subject_timeout_s);
      auto farewell = std::make_unique<SlotFrame>();
      farewell->subject = it->first;
      farewell->farewell = true;
      ++counters.subjects_dropped;
      ++frames_queued;
      to_solve.enqueue(std::move(farewell));
      it = mappers.erase(it);
    }
  }

  void push(const MarkerFrame& frame, std::uint64_t receive_time_ns) {
    ++counters.frames_in;
    const std::uint64_t now_ns = monotonic_ns();
    if (now_ns - last_sweep_ns >= sweep_every_ns) drop_silent_subjects(now_ns);
    auto it = mappers.find(frame.subject);
    if (it == mappers.end() && mappers.size() >= static_cast<std::size_t>(options.max_subjects)) drop_silent_subjects(now_ns);
    if (it == mappers.end()) {
      // Every subject costs a ring, a stream and a published skeleton: a bounded number of them.
      if (mappers.size() >= static_cast<std::size_t>(options.max_subjects)) {
        ++counters.subjects_refused;
        subject_log.warn(fmt::format("subject '{}' refused: already solving the limit of {} subjects (max_subjects)",
                                     printable(frame.subject), options.max_subjects));
        return;
      }
      it = mappers.emplace(frame.subject, PushedSubject{MarkerMapper(solver->marker_slots(), options.max_marker_distance_mm), now_ns}).first;
    }
    it->second.last_ns = now_ns;
    std::unique_ptr<SlotFrame> slot;
    if (!free_frames.try_dequeue(slot)) {  // the solve thread is far behind: never queue unbounded
      ++counters.skipped;
      ++it->second.skipped;
      return;
    }
    slot->skipped_before = std::exchange(it->second.skipped, 0);
    auto& mapper = it->second.mapper;
    const auto report = mapper.map(frame, slot->positions_mm.data(), slot->observed.data());
    for (const auto& label : mapper.take_new_unknown_labels())
      spdlog::info("subject '{}': ignoring marker label '{}' (not in the solver's marker set)", printable(frame.subject),
                   printable(label));
    if (report.unknown && mapper.unknown_log_full())
      unknown_log.warn(fmt::format("subject '{}' frame {}: {} labels not in the solver's marker set (the first {} names "
                                   "were logged; further ones are counted only)", printable(frame.subject), frame.frame_number,
                                   report.unknown, MarkerMapper::max_reported_unknown));
    counters.unknown_labels += static_cast<std::uint64_t>(report.unknown);
    counters.duplicate_labels += static_cast<std::uint64_t>(report.duplicates);
    counters.non_finite += static_cast<std::uint64_t>(report.non_finite);
    counters.out_of_range += static_cast<std::uint64_t>(report.out_of_range);
    if (report.duplicates || report.non_finite || report.out_of_range)
      bad_log.warn(fmt::format("subject '{}' frame {}: {} duplicate labels, {} NaN/infinite positions, {} markers over {:g} m from "
                               "the origin (treated as missing)", printable(frame.subject), frame.frame_number,
                               report.duplicates, report.non_finite, report.out_of_range, options.max_marker_distance_mm / 1000));
    slot->subject = frame.subject;
    slot->stamp = {frame.frame_number, frame.capture_time_ns, receive_time_ns, frame.timecode};
    ++frames_queued;
    to_solve.enqueue(std::move(slot));
  }

  std::unique_ptr<PoseFrame> pooled_pose() {
    std::lock_guard<std::mutex> lock(poses_mutex);
    if (pool.empty()) return std::make_unique<PoseFrame>();  // only while a taker holds several
    auto p = std::move(pool.back());
    pool.pop_back();
    return p;
  }

  void recycle(std::unique_ptr<PoseFrame> p) {
    std::lock_guard<std::mutex> lock(poses_mutex);
    pool.push_back(std::move(p));
  }

  void publish(std::unique_ptr<PoseFrame> p) {
    {
      std::lock_guard<std::mutex> lock(poses_mutex);
      if (poses.size() >= static_cast<std::size_t>(options.poses_queued)) {  // nobody is taking them
        pool.push_back(std::move(poses.front()));
        poses.pop_front();
        ++counters.poses_unread;
      }
      poses.push_back(std::move(p));
      ++counters.poses_solved;
    }
    poses_ready.notify_one();
  }

  // Stamps a solved pose with its own frame's identity (and the newest frame's arrival) and
  // hands it to the takers.
  void finish(std::unique_ptr<PoseFrame> pose, const std::string& name, const SubjectState& state, const FrameStamp& own,
              const FrameStamp& newest, int k, const float* positions_mm, const std::uint8_t* observed) {
    if (state.rigid && calibration && options.online_calibration)  // a network's own pose guides its calibration
      calibration->guide(name, own.receive_time_ns, *pose);
    if (state.rigid) state.rigid->apply(*pose, positions_mm, observed);
    converter.convert(*pose);
    pose->subject = name;
    pose->skeleton_version = state.skeleton_version;
    pose->frame_number = own.frame_number;
    pose->timecode = own.timecode;
    pose->capture_time_ns = own.capture_time_ns ? own.capture_time_ns : newest.capture_time_ns;
    pose->receive_time_ns = newest.receive_time_ns;
    pose->publish_time_ns = 0;
    pose->lookahead_frames = static_cast<std::uint16_t>(k);
    publish(std::move(pose));
  }

  void solve_newest(const std::string& name, SubjectState& state, int t, int k) {
    counters.skipped += static_cast<std::uint64_t>(state.pending - 1);
    state.pending = 0;
    if (state.ring.filled() <= k) return;  // lookahead not yet available
    auto pose = pooled_pose();
    const int target = t - 1 - k;
    pose->solve_start_ns = wall_clock_ns();
    if (!solver->solve(state.ring.window(), target, *pose)) {
      ++counters.solve_failures;
      recycle(std::move(pose));
      return;
    }
    const MarkerWindow w = state.ring.window();
    finish(std::move(pose), name, state, state.ring.stamp(target), state.ring.stamp(t - 1), k, w.position(target, 0),
           w.observed + static_cast<std::size_t>(target) * w.markers);
  }

  // Streaming solvers: every admitted frame, in order; a gap enters as unobserved frames (as in
  // the window ring) and a restart starts the stream over.
  void solve_streamed(const std::string& name, SubjectState& state, const SlotFrame& f, const Admission& a) {
    if (!state.stream) state.stream = solver->open_stream();
    if (a.kind == Admission::restarted) state.stream->reset();
    auto pose = pooled_pose();
    for (std::int64_t i = 0; a.kind == Admission::appended && i < a.gap; ++i)  // gap < T: bounded
      state.stream->push(empty_positions.data(), empty_observed.data(), *pose);
    pose->solve_start_ns = wall_clock_ns();
    if (!state.stream->push(f.positions_mm.data(), f.observed.data(), *pose)) {
      ++counters.solve_failures;
      recycle(std::move(pose));
      return;
    }
    finish(std::move(pose), name, state, f.stamp, f.stamp, 0, f.positions_mm.data(), f.observed.data());
  }

  // Actors given since the last frame: known subjects take them now, others when they appear.
  void take_new_actors(std::map<std::string, SubjectState>& subjects) {
    std::lock_guard<std::mutex> lock(actors_mutex);
    for (auto& [name, actor] : new_actors) {
      if (auto it = subjects.find(name); it != subjects.end()) apply_actor(name, it->second, actor);
      if (calibration) calibration->give(name);
      options.actors.insert_or_assign(name, std::move(actor));
    }
    new_actors.clear();
    have_new_actors = false;
  }

  // A dropped subject: nothing of it stays (a given actor stays in options.actors for its return).
  void forget(std::map<std::string, SubjectState>& subjects, const std::string& name) {
    subjects.erase(name);
    if (calibration) calibration->forget(name);
    std::lock_guard<std::mutex> lock(skeletons_mutex);
    skeletons.erase(name);
  }

  void run_solve() {
    std::map<std::string, SubjectState> subjects;
    std::vector<std::unique_ptr<SlotFrame>> batch(64);
    const int t = solver->window_frames();
    const int m = static_cast<int>(solver->marker_slots().size());
    const int k = std::clamp(options.lookahead_frames, 0, t - 1);
    while (!stopping.load(std::memory_order_relaxed)) {
      const std::size_t n = to_solve.wait_dequeue_bulk_timed(batch.begin(), batch.size(), milliseconds(20));
      // Window solvers, latest wins: admit everything into the rings, then solve each subject's
      // newest window once. Streaming solvers solve each frame as it is admitted.
      if (have_new_actors.load()) take_new_actors(subjects);
      for (std::size_t i = 0; i < n; ++i) {
        auto& f = batch[i];
        if (f->farewell) {
          forget(subjects, f->subject);
          f.reset();  // made for the farewell, not one of the pool's
          continue;
        }
        auto it = subjects.find(f->subject);
        if (it == subjects.end()) {
          it = subjects.emplace(f->subject, SubjectState{WindowRing(t, m), 0, nullptr, default_skeleton(f->subject).version, rigid_output(solver->skeleton())}).first;
          if (auto given = options.actors.find(f->subject); given != options.actors.end()) {
            apply_actor(f->subject, it->second, given->second);
            if (calibration) calibration->give(f->subject);
          }
        }
        const auto a = it->second.ring.push(f->stamp, f->positions_mm.data(), f->observed.data());
        if (a.kind == Admission::appended || a.kind == Admission::restarted) {
          // This process's own skips are `skipped` (counted by push), never a source's drops or
          // restarts: only the frames the source never sent count as dropped.
          const std::uint64_t own = std::min(f->skipped_before, a.missing);
          const bool source_restart = a.kind == Admission::restarted && (a.missing == 0 || a.missing - own >= static_cast<std::uint64_t>(t));
          if (a.kind == Admission::appended) counters.dropped += static_cast<std::uint64_t>(a.gap) - own;
          else if (!source_restart) counters.dropped += a.missing - own;
          if (source_restart) ++counters.source_restarts;
          if (calibration && options.online_calibration) {
            if (source_restart) calibration->restart(it->first);
            calibration->offer(it->first, f->stamp.receive_time_ns, f->positions_mm.data(), f->observed.data());
            if (auto actor = calibration->take(it->first)) apply_actor(it->first, it->second, *actor);
          }
          if (streaming) solve_streamed(it->first, it->second, *f, a);
          else ++it->second.pending;
        } else {
          ++counters.duplicates;
        }
        free_frames.enqueue(std::move(f));
      }
      for (auto& [name, state] : subjects)
        if (state.pending > 0) solve_newest(name, state, t, k);
      frames_done += n;
    }
  }
};

SolveEngine::SolveEngine(std::unique_ptr<PoseSolver> solver, EngineOptions options)
    : impl_(std::make_unique<Impl>(std::move(solver), options)) {
  auto& i = *impl_;
  i.solve_thread = std::thread([&i] {
    try {
      i.run_solve();
    } catch (const std::exception& e) {  // allocation failures, a solver's stream that could not open
      spdlog::error("solve thread stopped: {}; no subject gets another pose", e.what());
      i.solve_failed = true;
    }
    i.solve_running = false;
  });
}

SolveEngine::~SolveEngine() {
  impl_->stopping = true;
  impl_->solve_thread.join();
}

void SolveEngine::push(const MarkerFrame& frame, std::uint64_t receive_time_ns) { impl_->push(frame, receive_time_ns); }

bool SolveEngine::take_next(PoseFrame& out, std::chrono::milliseconds timeout) {
  auto& i = *impl_;
  std::unique_ptr<PoseFrame> p;
  {
    std::unique_lock<std::mutex> lock(i.poses_mutex);
    if (!i.poses_ready.wait_for(lock, timeout, [&] { return !i.poses.empty(); })) return false;
    p = std::move(i.poses.front());
    i.poses.pop_front();
  }
  std::swap(out, *p);  // both keep their buffers: no allocation in steady state
  i.recycle(std::move(p));
  return true;
}

bool SolveEngine::take_latest(const std::string& subject, PoseFrame& out) {
  auto& i = *impl_;
  std::unique_ptr<PoseFrame> p;
  {
    std::lock_guard<std::mutex> lock(i.poses_mutex);
    for (auto it = i.poses.rbegin(); it != i.poses.rend(); ++it) {
      if ((*it)->subject != subject) continue;
      p = std::move(*it);
      break;
    }
    if (!p) return false;
    // Everything older of this subject is superseded.
    std::size_t kept = 0;
    for (std::size_t r = 0; r < i.poses.size(); ++r) {
      auto& q = i.poses[r];
      if (!q) continue;
      if (q->subject == subject) {
        i.pool.push_back(std::move(q));
      } else if (kept != r) {
        i.poses[kept++] = std::move(q);
      } else {
        ++kept;
      }
    }
    i.poses.resize(kept);
  }
  std::swap(out, *p);
  i.recycle(std::move(p));
  return true;
}

void SolveEngine::flush() {
  const auto queued = impl_->frames_queued.load();
  while (impl_->frames_done.load() < queued && impl_->solve_running.load())
    std::this_thread::sleep_for(milliseconds(1));
}

SkeletonDefinition SolveEngine::skeleton(const std::string& subject) const {
  {
    std::lock_guard<std::mutex> lock(impl_->skeletons_mutex);
    if (auto it = impl_->skeletons.find(subject); it != impl_->skeletons.end()) return it->second;
  }
  return impl_->default_skeleton(subject);
}

EngineCounters SolveEngine::counters() const { return impl_->counters.snapshot(); }

SubjectCalibration SolveEngine::calibration(const std::string& subject) const {
  return impl_->calibration ? impl_->calibration->state(subject) : SubjectCalibration::of(subject);
}

bool SolveEngine::freeze_calibration(const std::string& subject) {
  return impl_->calibration && impl_->calibration->freeze(subject);
}

void SolveEngine::set_actor(const std::string& subject, fit::Actor actor) {
  const SkeletonDefinition& raw = impl_->solver->skeleton();
  const std::vector<int> parents = parents_of(raw);
  if (actor.joints != raw.joint_names || actor.body.parents != parents)
    throw BadInputError(fit::actor_label(actor) + ": its skeleton (" + actor.skeleton + ", " + std::to_string(actor.joints.size()) +
                        " joints) is not the " + impl_->info.solver + " solver's (" + std::to_string(raw.joint_names.size()) + " joints)");
  fit::KinematicBody reference;  // the solver's own bones: what a person's are measured against
  reference.parents = parents;
  reference.bone_mm = bones_of(raw);
  if (const auto problem = fit::bone_implausibility(actor.body, reference, raw.joint_names); !problem.empty())
    throw BadInputError(fit::actor_label(actor) + ": not a person's skeleton: " + problem);
  std::lock_guard<std::mutex> lock(impl_->actors_mutex);
  impl_->new_actors.insert_or_assign(subject, std::move(actor));
  impl_->have_new_actors = true;
}

const EngineInfo& SolveEngine::info() const { return impl_->info; }
bool SolveEngine::failed() const noexcept { return impl_->solve_failed.load(); }
const std::vector<std::string>& SolveEngine::marker_slots() const { return impl_->solver->marker_slots(); }
int SolveEngine::window_frames() const { return impl_->solver->window_frames(); }

}  // namespace usolver
