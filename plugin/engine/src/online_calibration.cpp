#include "usolver/plugin/online_calibration.hpp"

#include <spdlog/spdlog.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "usolver/core/printable.hpp"
#include "usolver/fit/actor_calibration.hpp"
#include "usolver/fit/guide_joints.hpp"
#include "usolver/fit/kinematic_fit.hpp"
#include "usolver/plugin/rigid_output.hpp"

namespace usolver {
namespace {

// A calibration is background work with a guaranteed share: at nice 5 (the default) it gets about
// a quarter of a core against one busy nice-0 process, so a saturated machine still calibrates
// within seconds (at nice 19, 1.5 %, beside two busy processes no actor came in a 23-s take; at
// SCHED_IDLE none ever did beside two training runs). The worker stays there for its whole life:
// the solve thread never waits on its lock (offer and take only try it), so nothing inverts, and an
// unprivileged thread could not go back to a lower nice value.
void lower_this_threads_priority(int nice) { setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), nice); }

constexpr double gate_tolerance_mm = 0.1;  // a refit this much worse on the held-back frames still ties

// Mean over `frames` frames of the tracked marker residual (RMS of inliers, mm) of `body`.
double held_back_residual_mm(const fit::KinematicBody& body, const float* xyz, const std::uint8_t* seen, int frames) {
  fit::KinematicFitter fitter(body);
  const std::size_t M = static_cast<std::size_t>(body.markers());
  std::vector<float> y(static_cast<std::size_t>(body.joints()) * 9);
  double sum = 0;
  int n = 0;
  for (int f = 0; f < frames; ++f)
    if (fitter.fit(xyz + static_cast<std::size_t>(f) * M * 3, seen + static_cast<std::size_t>(f) * M, y.data())) sum += fitter.last_rms_mm(), ++n;
  return n ? sum / n : std::numeric_limits<double>::infinity();
}

}  // namespace

OnlineCalibration::OnlineCalibration(fit::KinematicBody templ, std::vector<std::string> joints, std::string skeleton,
                                     motion::MarkerLayout layout, OnlineCalibrationOptions options)
    : template_(std::move(templ)),
      joints_(std::move(joints)),
      skeleton_(std::move(skeleton)),
      layout_(std::move(layout)),
      options_(std::move(options)),
      worker_([this] { work(); }) {}

OnlineCalibration::~OnlineCalibration() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void OnlineCalibration::offer(const std::string& name, std::uint64_t t_ns, const float* xyz, const std::uint8_t* observed) {
  const std::size_t M = static_cast<std::size_t>(template_.markers());
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock) return;  // the worker is copying a ring: this sample is skipped, the next one kept
  Subject& s = subjects_[name];
  using State = SubjectCalibration::State;
  if (s.status.state == State::given || s.status.state == State::frozen) return;
  if (s.status.state == State::none) {
    s.status.subject = name;
    s.status.state = State::collecting;
    s.restarted = true;
  }
  if (s.restarted) {  // a new stream: its first estimate after first_s of it
    s.restarted = false;
    s.first_ns = t_ns;
    s.due_ns = t_ns + static_cast<std::uint64_t>(options_.first_s * 1e9);
  }
  if (s.last_kept_ns && t_ns < s.last_kept_ns + static_cast<std::uint64_t>(1e9 / options_.sample_hz)) return;
  s.last_kept_ns = t_ns;
  const std::size_t kept = s.seen.size() / M, capacity = static_cast<std::size_t>(options_.max_frames), Y = pose_floats();
  if (kept < capacity) {
    s.xyz.insert(s.xyz.end(), xyz, xyz + M * 3);
    s.seen.insert(s.seen.end(), observed, observed + M);
    s.poses.insert(s.poses.end(), Y, std::numeric_limits<float>::quiet_NaN());
    s.newest = kept;
  } else {  // bounded: the oldest goes, overwritten in place (no shifting on the solve thread)
    std::copy(xyz, xyz + M * 3, s.xyz.begin() + static_cast<std::ptrdiff_t>(s.oldest * M * 3));
    std::copy(observed, observed + M, s.seen.begin() + static_cast<std::ptrdiff_t>(s.oldest * M));
    std::fill_n(s.poses.begin() + static_cast<std::ptrdiff_t>(s.oldest * Y), Y, std::numeric_limits<float>::quiet_NaN());
    s.newest = s.oldest;
    s.oldest = (s.oldest + 1) % capacity;
  }
  if (t_ns >= s.due_ns && !s.busy) wake_.notify_one();
}

void OnlineCalibration::guide(const std::string& name, std::uint64_t t_ns, const PoseFrame& raw) {
  if (static_cast<int>(raw.joints.size()) != template_.joints()) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock) return;  // the worker is copying a ring: this frame calibrates unguided
  auto it = subjects_.find(name);
  if (it == subjects_.end() || it->second.seen.empty() || it->second.last_kept_ns != t_ns) return;  // not a kept frame
  pose_values(raw, it->second.poses.data() + it->second.newest * pose_floats());
}

std::optional<fit::Actor> OnlineCalibration::take(const std::string& name) {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock) return std::nullopt;  // the worker holds it: the next frame takes the actor
  auto it = subjects_.find(name);
  if (it == subjects_.end() || !it->second.result) return std::nullopt;
  std::optional<fit::Actor> out = std::move(it->second.result);
  it->second.result.reset();
  return out;
}

void OnlineCalibration::give(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  Subject& s = subjects_[name];
  s.status.subject = name;
  s.status.state = SubjectCalibration::State::given;
  s.forget();
}

bool OnlineCalibration::freeze(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = subjects_.find(name);
  if (it == subjects_.end()) return false;
  if (it->second.status.state != SubjectCalibration::State::given) it->second.status.state = SubjectCalibration::State::frozen;
  it->second.forget();
  return true;
}

void OnlineCalibration::restart(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = subjects_.find(name);
  if (it == subjects_.end()) return;
  it->second.forget();
  it->second.last_kept_ns = 0;
  it->second.restarted = true;
}

void OnlineCalibration::forget(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = subjects_.find(name);
  if (it == subjects_.end()) return;
  if (!it->second.busy) {
    subjects_.erase(it);
    return;
  }
  it->second = Subject{};  // a fresh one, should the name come back while the worker finishes
  it->second.busy = it->second.forgotten = true;
}

SubjectCalibration OnlineCalibration::state(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = subjects_.find(name);
  if (it == subjects_.end()) return SubjectCalibration::of(name);
  return it->second.status;
}

void OnlineCalibration::work() {
  lower_this_threads_priority(options_.nice);
  const int M = template_.markers();
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    // The subject most overdue, if any.
    Subject* next = nullptr;
    for (auto& [name, s] : subjects_)
      if (!s.busy && !s.seen.empty() && s.last_kept_ns >= s.due_ns &&
          (s.status.state == SubjectCalibration::State::collecting || s.status.state == SubjectCalibration::State::calibrated ||
           s.status.state == SubjectCalibration::State::rejected) &&
          (!next || s.due_ns < next->due_ns))
        next = &s;
    if (!next) {
      wake_.wait_for(lock, std::chrono::milliseconds(200));
      continue;
    }
    Subject& s = *next;
    s.busy = true;
    // In stream order: the ring's oldest frame first.
    std::vector<float> xyz = s.xyz;
    std::vector<std::uint8_t> seen = s.seen;
    std::vector<float> poses = s.poses;
    std::rotate(xyz.begin(), xyz.begin() + static_cast<std::ptrdiff_t>(s.oldest * M * 3), xyz.end());
    std::rotate(seen.begin(), seen.begin() + static_cast<std::ptrdiff_t>(s.oldest * M), seen.end());
    std::rotate(poses.begin(), poses.begin() + static_cast<std::ptrdiff_t>(s.oldest * pose_floats()), poses.end());
    const std::string name = s.status.subject;
    const std::uint64_t until_ns = s.last_kept_ns;  // the stream time this calibration covers
    const double seconds = static_cast<double>(until_ns - s.first_ns) / 1e9;
    const fit::KinematicBody current = s.published ? *s.published : template_;
    lock.unlock();
    const int kept = static_cast<int>(seen.size() / static_cast<std::size_t>(M));
    const int held = options_.hold_back && kept >= 25 ? std::clamp(kept / 5, 5, 60) : 0;
    fit::CalibrationOptions options;
    options.max_frames = options_.picks;
    poses.resize(static_cast<std::size_t>(kept - held) * pose_floats());  // the frames calibrated on
    std::vector<float> guides;
    fit::KinematicBody start = template_;  // guided: on the bones the proportions predict from the poses' limbs
    if (std::any_of(poses.begin(), poses.end(), [](float v) { return std::isfinite(v); })) {
      if (options_.proportions && options_.proportions->joints() == start.joints()) {
        const Eigen::VectorXd limbs = fit::limb_lengths_of_poses(*options_.proportions, start.parents, poses.data(), kept - held);
        if (limbs.allFinite()) start.bone_mm = fit::predict_bones(*options_.proportions, limbs);
      }
      guides = fit::guide_joints_of_poses(start, kept - held, poses);
      options.guide_joints_mm = guides.data();
    }
    fit::BodyCalibration report;
    fit::Actor actor = fit::calibrate_actor(start, joints_, skeleton_, layout_, xyz.data(), seen.data(), kept - held, options, &report);
    std::string worse;  // why the new actor explains the held-back frames no better than the current one
    if (held > 0 && !report.frames.empty() && report.implausible.empty()) {
      const std::size_t from = static_cast<std::size_t>(kept - held);
      const double now_mm = held_back_residual_mm(current, xyz.data() + from * M * 3, seen.data() + from * M, held);
      const double new_mm = held_back_residual_mm(actor.body, xyz.data() + from * M * 3, seen.data() + from * M, held);
      if (!(new_mm <= now_mm + gate_tolerance_mm)) {  // worse, beyond a tie (a clean stream's refits tie)
        char text[200];
        std::snprintf(text, sizeof text, "a refit explains the newest %d frames worse (%.1f mm) than the %s (%.1f mm)", held, new_mm,
                      s.published ? "current actor" : "template", now_mm);
        worse = text;
      }
    }
    actor.name = name;
    actor.source = "online calibration of subject '" + printable(name) + "' on " + std::to_string(static_cast<int>(seconds)) + " s of its stream";
    lock.lock();
    s.busy = false;  // std::map never moves its nodes: `s` is still this subject
    if (stopping_) break;
    if (s.forgotten) {  // dropped while it ran: its result belongs to nobody
      s.forgotten = false;
      if (s.seen.empty() && s.status.state == SubjectCalibration::State::none) subjects_.erase(name);
      continue;
    }
    using State = SubjectCalibration::State;
    if (s.status.state != State::collecting && s.status.state != State::calibrated && s.status.state != State::rejected) continue;
    s.due_ns = until_ns + static_cast<std::uint64_t>(options_.every_s * 1e9);
    if (report.frames.empty()) continue;  // nothing usable yet: try again later
    if (!report.implausible.empty()) {  // never published; a subject with an actor keeps it
      if (s.status.reason != report.implausible)
        spdlog::warn("subject '{}': calibration on {:.0f} s of its stream refused: {}", printable(name), seconds, report.implausible);
      s.status.reason = report.implausible;
      if (s.status.state == State::collecting) s.status.state = State::rejected;
      continue;
    }
    if (!worse.empty()) {  // plausible, but no improvement: the current actor (or the template) stays
      if (s.status.reason != worse) spdlog::info("subject '{}': refit on {:.0f} s of its stream not published: {}", printable(name), seconds, worse);
      s.status.reason = worse;
      continue;
    }
    s.published = actor.body;
    s.status.reason.clear();
    ++s.status.updates;
    s.status.rms_mm = static_cast<float>(report.rms_mm);
    s.status.seconds = static_cast<float>(seconds);
    s.status.state = options_.freeze_after_s > 0 && seconds >= options_.freeze_after_s ? SubjectCalibration::State::frozen
                                                                                      : SubjectCalibration::State::calibrated;
    spdlog::info("subject '{}': actor calibrated on {:.0f} s of its stream ({} frames picked), RMS residual {:.1f} mm{}", printable(name),
                 seconds, report.frames.size(), report.rms_mm, s.status.state == SubjectCalibration::State::frozen ? "; frozen" : "");
    s.result = std::move(actor);
  }
}

}  // namespace usolver
