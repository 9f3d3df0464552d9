#include "usolver/plugin/plugin_engine.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <stdexcept>

#include "usolver/plugin/c_conversions.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/core/rate_limited_log.hpp"

namespace usolver {
namespace {

const usolver_api& api() {
  static const usolver_api* table = usolver_get_api(USOLVER_ABI_VERSION);
  if (!table) throw std::runtime_error("libusolver.so does not implement ABI version " + std::to_string(USOLVER_ABI_VERSION));
  return *table;
}


}  // namespace

struct PluginEngine::Impl {
  const usolver_api& c = api();
  usolver_engine* handle = nullptr;
  SkeletonDefinition skeleton;
  EngineInfo info;
  // push() side: the frame in C form, reusing its buffers.
  std::vector<const char*> names;
  std::vector<float> positions;
  std::vector<std::uint8_t> validity;
  RateLimitedLog push_log;
  std::atomic<bool> failed{false};
  // take_next() side.
  std::vector<usolver_joint_pose> joints;
  std::vector<float> confidence;

  ~Impl() { c.destroy(handle); }
};

PluginEngine::PluginEngine(const PluginEngineOptions& o) : impl_(std::make_unique<Impl>()) {
  auto& i = *impl_;
  usolver_options co;
  i.c.default_options(&co);
  co.solver = o.solver.c_str();
  co.marker_profile = o.marker_profile.empty() ? nullptr : o.marker_profile.c_str();
  co.threads = o.threads;
  co.lookahead_frames = o.lookahead_frames;
  co.max_subjects = o.max_subjects;
  co.online_calibration = o.online_calibration ? 1 : 0;
  co.calibration_freeze_s = static_cast<float>(o.calibration_freeze_s);
  co.calibration_nice = o.calibration_nice;
  co.refine_with_actor = o.refine_with_actor ? 1 : 0;
  co.subject_timeout_s = static_cast<float>(o.subject_timeout_s);
  co.max_marker_distance_mm = static_cast<float>(o.max_marker_distance_m * 1000);
  const auto r = i.c.create(o.model_path.empty() ? nullptr : o.model_path.c_str(), o.output_profile.c_str(), &co, &i.handle);
  if (r == USOLVER_ERROR_INPUT) throw BadInputError(i.c.last_error());
  if (r != USOLVER_OK) throw std::invalid_argument(i.c.last_error());
  for (const auto& [subject, path] : o.actors) {
    const auto a = i.c.set_actor(i.handle, subject.c_str(), path.c_str());
    if (a == USOLVER_ERROR_MODEL) throw BadInputError(i.c.last_error());
    if (a != USOLVER_OK) throw std::invalid_argument(i.c.last_error());
  }
  usolver_skeleton s;
  i.c.get_skeleton(i.handle, &s);
  for (std::uint32_t j = 0; j < s.joint_count; ++j) {
    i.skeleton.joint_names.emplace_back(s.joint_names[j]);
    i.skeleton.parents.push_back(s.parents[j]);
    i.skeleton.rest_offsets.push_back(c_abi::vec_from_c(s.rest_offsets + 3 * j));
  }
  i.skeleton.profile = s.profile;
  i.skeleton.length_unit = s.length_unit;
  i.skeleton.up_axis = s.up_axis;
  i.skeleton.handedness = s.handedness;
  i.skeleton.solver = s.solver;
  i.info = {s.solver, s.model, std::string(s.solver) + " through libusolver.so " + i.c.version()};
  i.joints.resize(s.joint_count);
  i.confidence.resize(s.joint_count);
}

PluginEngine::~PluginEngine() = default;
PluginEngine::PluginEngine(PluginEngine&&) noexcept = default;
PluginEngine& PluginEngine::operator=(PluginEngine&&) noexcept = default;

void PluginEngine::push(const MarkerFrame& frame, std::uint64_t receive_time_ns) {
  auto& i = *impl_;
  const auto n = frame.names.size();
  i.names.resize(n);
  i.positions.resize(3 * n);
  i.validity.resize(n);
  for (std::size_t m = 0; m < n; ++m) {
    i.names[m] = frame.names[m].c_str();
    i.positions[3 * m] = frame.positions_mm[m].x;
    i.positions[3 * m + 1] = frame.positions_mm[m].y;
    i.positions[3 * m + 2] = frame.positions_mm[m].z;
    i.validity[m] = static_cast<std::uint8_t>(frame.validity[m]);
  }
  const usolver_timecode tc = frame.timecode ? c_abi::to_c(*frame.timecode) : usolver_timecode{};
  const usolver_marker_frame f{frame.subject.c_str(), frame.frame_number, frame.capture_time_ns, receive_time_ns,
                               static_cast<std::uint32_t>(n), i.names.data(), i.positions.data(), i.validity.data(),
                               frame.timecode ? &tc : nullptr};
  const auto r = i.c.push_frame(i.handle, &f);
  if (r == USOLVER_ERROR_INTERNAL) i.failed = true;  // the engine behind the ABI cannot solve any more
  if (r != USOLVER_OK) i.push_log.warn(i.c.last_error());
}

bool PluginEngine::take_next(PoseFrame& out, std::chrono::milliseconds timeout) {
  auto& i = *impl_;
  usolver_pose p{};
  p.struct_size = sizeof p;
  p.joint_capacity = static_cast<std::uint32_t>(i.joints.size());
  p.joints = i.joints.data();
  p.confidence = i.confidence.data();
  const auto r = i.c.take_next_pose(i.handle, static_cast<std::int32_t>(timeout.count()), &p);
  if (r != USOLVER_OK) {
    if (r != USOLVER_NO_POSE) spdlog::error("take_next_pose: {}", i.c.last_error());
    return false;
  }
  out.subject.assign(p.subject);
  out.frame_number = p.frame_number;
  if (p.has_timecode) out.timecode = c_abi::from_c(p.timecode);
  else out.timecode.reset();
  out.capture_time_ns = p.capture_time_ns;
  out.receive_time_ns = p.receive_time_ns;
  out.solve_start_ns = p.solve_start_ns;
  out.publish_time_ns = 0;
  out.lookahead_frames = static_cast<std::uint16_t>(p.lookahead_frames);
  out.quality = p.quality;
  out.skeleton_version = p.skeleton_version;
  out.joints.resize(p.joint_count);
  out.confidence.assign(i.confidence.begin(), i.confidence.begin() + p.joint_count);
  for (std::uint32_t j = 0; j < p.joint_count; ++j) out.joints[j] = c_abi::from_c(i.joints[j]);
  return true;
}

void PluginEngine::flush() { impl_->c.flush(impl_->handle); }

SkeletonDefinition PluginEngine::skeleton(const std::string& subject) const {
  SkeletonDefinition d = impl_->skeleton;
  d.subject = subject;
  usolver_skeleton s;
  if (impl_->c.get_subject_skeleton(impl_->handle, subject.c_str(), &s) == USOLVER_OK)  // its actor's bones
    for (std::uint32_t j = 0; j < s.joint_count && j < d.rest_offsets.size(); ++j) d.rest_offsets[j] = c_abi::vec_from_c(s.rest_offsets + 3 * j);
  d.version = skeleton_version(d);
  return d;
}

SubjectCalibration PluginEngine::calibration(const std::string& subject) const {
  usolver_calibration c{};
  c.struct_size = sizeof c;
  SubjectCalibration out = SubjectCalibration::of(subject);
  if (impl_->c.get_calibration(impl_->handle, subject.c_str(), &c) != USOLVER_OK) return out;
  out.state = static_cast<SubjectCalibration::State>(c.state);
  out.updates = c.updates;
  out.rms_mm = c.rms_mm;
  out.seconds = c.seconds;
  out.reason = c.reason;
  return out;
}

bool PluginEngine::freeze_calibration(const std::string& subject) {
  return impl_->c.freeze_calibration(impl_->handle, subject.c_str()) == USOLVER_OK;
}

EngineCounters PluginEngine::counters() const {
  usolver_counters c{};
  c.struct_size = sizeof c;
  impl_->c.get_counters(impl_->handle, &c);
  EngineCounters out;
#define USOLVER_FROM_C(name, c_name, meaning) out.name = c.c_name;
  USOLVER_ENGINE_COUNTERS(USOLVER_FROM_C)
#undef USOLVER_FROM_C
  return out;
}

const EngineInfo& PluginEngine::info() const { return impl_->info; }
bool PluginEngine::failed() const noexcept { return impl_->failed.load(); }

}  // namespace usolver
