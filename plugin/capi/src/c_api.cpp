// libusolver.so: the C ABI of usolver.h over SolveEngine. Every entry point catches everything;
// errors become a usolver_result and this thread's last error message.
#include "usolver.h"

#include <atomic>
#include <cmath>
#include <cstddef>
#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <string>

#include "c_api_table.hpp"
#include "usolver/plugin/c_conversions.hpp"
#include "usolver/plugin/solve_engine.hpp"
#include "usolver/fit/actor.hpp"
#include "usolver/solver/cluster_solver.hpp"
#include "usolver/solver/kinematic_solver.hpp"
#include "usolver/solver/network_solver.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/core/printable.hpp"

// A skeleton and the C arrays get_skeleton points into.
struct CSkeleton {
  usolver::SkeletonDefinition def;
  std::vector<const char*> joint_names;
  std::vector<float> rest_offsets;
  void set(usolver::SkeletonDefinition d) {
    def = std::move(d);
    joint_names.clear(), rest_offsets.clear();
    for (const auto& n : def.joint_names) joint_names.push_back(n.c_str());
    for (const auto& r : def.rest_offsets) rest_offsets.insert(rest_offsets.end(), {r.x, r.y, r.z});
  }
};

struct usolver_engine {
  std::unique_ptr<usolver::SolveEngine> engine;
  CSkeleton skeleton;  // in the output profile, before any actor
  std::mutex subject_skeletons_mutex;
  std::map<std::string, CSkeleton> subject_skeletons;  // get_subject_skeleton's, per subject
  std::atomic<std::uint64_t> rejected_frames{0};
  usolver::MarkerFrame scratch;  // push_frame's, one pushing thread
};

namespace {
using namespace usolver;

thread_local std::string last_error_message;

usolver_result fail(usolver_result code, std::string message) {
  last_error_message = std::move(message);
  return code;
}

// Runs body, turning any exception into an error code; body returns the result itself.
template <typename Body>
usolver_result guarded(Body body) noexcept {
  try {
    return body();
  } catch (const BadInputError& e) {
    return fail(USOLVER_ERROR_INPUT, e.what());
  } catch (const std::exception& e) {
    return fail(USOLVER_ERROR_INTERNAL, e.what());
  } catch (...) {
    return fail(USOLVER_ERROR_INTERNAL, "unknown error");
  }
}

std::string out_of_range(const char* name, std::int32_t value, std::int32_t lo, std::int32_t hi) {
  if (value >= lo && value <= hi) return {};
  return std::string("options.") + name + " is " + std::to_string(value) + ", expected " + std::to_string(lo) + ".." +
         std::to_string(hi);
}

usolver_result create(const char* model_path, const char* output_profile, const usolver_options* user,
                      usolver_engine** out) {
  return guarded([&]() -> usolver_result {
    if (!out) return fail(USOLVER_ERROR_ARGUMENT, "create: the output pointer is NULL");
    *out = nullptr;
    usolver_options o;
    c_abi::default_options(&o);
    if (user) {
      // An older host's options end sooner: what it did not set keeps its default.
      if (user->struct_size < c_abi::options_size_v1 || user->struct_size > sizeof(usolver_options))
        return fail(USOLVER_ERROR_ARGUMENT, "create: options.struct_size is " + std::to_string(user->struct_size) +
                                                ", expected " + std::to_string(sizeof(usolver_options)) + " (or ABI 1's " +
                                                std::to_string(c_abi::options_size_v1) + ", ABI 2's " +
                                                std::to_string(c_abi::options_size_v2) + "; call default_options first)");
      std::memcpy(&o, user, user->struct_size);
    }
    if (auto problem = c_abi::options_problem(o); !problem.empty()) return fail(USOLVER_ERROR_ARGUMENT, "create: " + problem);
    const auto profile = parse_output_profile(output_profile ? output_profile : "raw");
    if (!profile)
      return fail(USOLVER_ERROR_ARGUMENT, std::string("create: unknown output profile '") + output_profile +
                                              "' (expected raw, unreal or unity)");
    const std::string solver_name = o.solver ? o.solver : "usolver";
    std::unique_ptr<PoseSolver> solver;
    if (solver_name == "usolver") {
      solver = make_network_solver(model_path ? model_path : default_streaming_model_path(), o.threads);
    } else if (solver_name == "usolver-actor") {
      solver = make_actor_network_solver(model_path ? model_path : default_actor_model_path());
    } else if (solver_name == "ik") {
      solver = make_kinematic_solver(model_path ? model_path : default_model_path(), motion::default_marker_layout_path());
    } else if (solver_name == "cluster") {
      solver = make_cluster_solver(load_marker_profile(o.marker_profile ? o.marker_profile : default_profile_path()));
    } else {
      return fail(USOLVER_ERROR_ARGUMENT, "create: unknown solver '" + solver_name + "' (expected usolver, usolver-actor, ik or cluster)");
    }
    if (o.lookahead_frames < 0 || o.lookahead_frames >= solver->window_frames())
      return fail(USOLVER_ERROR_ARGUMENT, "create: lookahead_frames " + std::to_string(o.lookahead_frames) +
                                              " is outside 0.." + std::to_string(solver->window_frames() - 1));
    EngineOptions eo;
    eo.profile = *profile;
    eo.lookahead_frames = o.lookahead_frames;
    eo.frames_in_flight = o.frames_in_flight;
    eo.poses_queued = o.poses_queued;
    eo.max_subjects = o.max_subjects;
    eo.online_calibration = o.online_calibration != 0;
    eo.calibration.freeze_after_s = o.calibration_freeze_s;
    eo.calibration.nice = o.calibration_nice;
    eo.refine_with_actor = o.refine_with_actor != 0;
    eo.subject_timeout_s = o.subject_timeout_s;
    eo.max_marker_distance_mm = o.max_marker_distance_mm;
    auto e = std::make_unique<usolver_engine>();
    e->engine = std::make_unique<SolveEngine>(std::move(solver), eo);
    e->skeleton.set(e->engine->skeleton(""));
    *out = e.release();
    return USOLVER_OK;
  });
}

void destroy(usolver_engine* engine) { delete engine; }  // joins the solve thread

// Why a frame cannot be used, or empty.
std::string frame_problem(const usolver_engine& e, const usolver_marker_frame& f) {
  if (!f.subject) return "subject is NULL";
  if (!*f.subject) return "subject is empty";
  if (std::strlen(f.subject) >= USOLVER_SUBJECT_CAPACITY)
    return "subject is longer than " + std::to_string(USOLVER_SUBJECT_CAPACITY - 1) + " bytes";
  if (f.marker_count > max_markers_per_frame)
    return std::to_string(f.marker_count) + " markers, more than " + std::to_string(max_markers_per_frame);
  if (f.marker_count > 0 && !f.positions_mm) return "positions_mm is NULL";
  const auto slots = e.engine->marker_slots().size();
  if (!f.names && f.marker_count != slots)
    return "names is NULL (slot order) but marker_count is " + std::to_string(f.marker_count) + ", not the " +
           std::to_string(slots) + " marker slots";
  for (std::uint32_t m = 0; m < f.marker_count; ++m) {
    if (f.names && !f.names[m]) return "names[" + std::to_string(m) + "] is NULL";
    if (f.validity && f.validity[m] > USOLVER_MARKER_MISSING)
      return "validity[" + std::to_string(m) + "] is " + std::to_string(f.validity[m]) + " (expected 0, 1 or 2)";
  }
  return {};
}

usolver_result push_frame(usolver_engine* e, const usolver_marker_frame* f) {
  return guarded([&]() -> usolver_result {
    if (!e || !f) return fail(USOLVER_ERROR_ARGUMENT, "push_frame: engine or frame is NULL");
    if (e->engine->failed())
      return fail(USOLVER_ERROR_INTERNAL, "push_frame: the engine's solve thread stopped on an error (see the log); "
                                          "destroy it and create another");
    if (auto problem = frame_problem(*e, *f); !problem.empty()) {
      ++e->rejected_frames;
      return fail(USOLVER_ERROR_ARGUMENT, "push_frame: frame " + std::to_string(f->frame_number) + ": " + problem);
    }
    auto& m = e->scratch;
    m.subject.assign(f->subject);
    m.frame_number = f->frame_number;
    m.capture_time_ns = f->capture_time_ns;
    if (f->timecode) m.timecode = c_abi::from_c(*f->timecode);
    else m.timecode.reset();
    const auto n = f->marker_count;
    if (f->names) {
      m.names.resize(n);
      for (std::uint32_t i = 0; i < n; ++i) m.names[i].assign(f->names[i]);
    } else if (m.names != e->engine->marker_slots()) {
      m.names = e->engine->marker_slots();
    }
    m.positions_mm.resize(n);
    m.validity.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      m.positions_mm[i] = {f->positions_mm[3 * i], f->positions_mm[3 * i + 1], f->positions_mm[3 * i + 2]};
      m.validity[i] = f->validity ? static_cast<MarkerValidity>(f->validity[i]) : MarkerValidity::valid;
    }
    e->engine->push(m, f->receive_time_ns ? f->receive_time_ns : wall_clock_ns());
    return USOLVER_OK;
  });
}

usolver_result check_pose_buffer(const usolver_engine* e, const usolver_pose* out, const char* call) {
  if (!e || !out) return fail(USOLVER_ERROR_ARGUMENT, std::string(call) + ": engine or pose is NULL");
  if (out->struct_size < c_abi::pose_size_v2)  // ABI 2's ends before skeleton_version
    return fail(USOLVER_ERROR_ARGUMENT, std::string(call) + ": pose.struct_size is " + std::to_string(out->struct_size) +
                                            ", expected " + std::to_string(sizeof(usolver_pose)));
  const auto joints = e->skeleton.def.joint_names.size();
  if (!out->joints || out->joint_capacity < joints)
    return fail(USOLVER_ERROR_CAPACITY, std::string(call) + ": pose.joints holds " +
                                            std::to_string(out->joints ? out->joint_capacity : 0) + " joints, the skeleton has " +
                                            std::to_string(joints));
  return USOLVER_OK;
}

void copy_pose(const PoseFrame& p, usolver_pose* out) {
  std::memset(out->subject, 0, sizeof out->subject);
  std::memcpy(out->subject, p.subject.data(), std::min<std::size_t>(p.subject.size(), USOLVER_SUBJECT_CAPACITY - 1));
  out->frame_number = p.frame_number;
  out->capture_time_ns = p.capture_time_ns;
  out->receive_time_ns = p.receive_time_ns;
  out->solve_start_ns = p.solve_start_ns;
  out->lookahead_frames = p.lookahead_frames;
  out->has_timecode = p.timecode.has_value();
  if (p.timecode) out->timecode = c_abi::to_c(*p.timecode);
  out->quality = p.quality;
  out->joint_count = static_cast<std::uint32_t>(p.joints.size());
  if (out->struct_size >= sizeof(usolver_pose)) out->skeleton_version = p.skeleton_version;
  for (std::size_t j = 0; j < p.joints.size(); ++j) {
    out->joints[j] = c_abi::to_c(p.joints[j]);
    if (out->confidence) out->confidence[j] = j < p.confidence.size() ? p.confidence[j] : 0.f;
  }
}

thread_local PoseFrame pose_scratch;  // keeps its buffers between takes on this thread

usolver_result take_next_pose(usolver_engine* e, std::int32_t timeout_ms, usolver_pose* out) {
  return guarded([&]() -> usolver_result {
    if (auto r = check_pose_buffer(e, out, "take_next_pose"); r != USOLVER_OK) return r;
    if (!e->engine->take_next(pose_scratch, std::chrono::milliseconds(std::max(0, timeout_ms)))) return USOLVER_NO_POSE;
    copy_pose(pose_scratch, out);
    return USOLVER_OK;
  });
}

usolver_result take_latest_pose(usolver_engine* e, const char* subject, usolver_pose* out) {
  return guarded([&]() -> usolver_result {
    if (auto r = check_pose_buffer(e, out, "take_latest_pose"); r != USOLVER_OK) return r;
    if (!subject) return fail(USOLVER_ERROR_ARGUMENT, "take_latest_pose: subject is NULL");
    if (!e->engine->take_latest(subject, pose_scratch)) return USOLVER_NO_POSE;
    copy_pose(pose_scratch, out);
    return USOLVER_OK;
  });
}

usolver_result flush(usolver_engine* e) {
  return guarded([&]() -> usolver_result {
    if (!e) return fail(USOLVER_ERROR_ARGUMENT, "flush: engine is NULL");
    e->engine->flush();
    if (e->engine->failed()) return fail(USOLVER_ERROR_INTERNAL, "flush: the engine's solve thread stopped on an error");
    return USOLVER_OK;
  });
}

void fill_skeleton(const usolver_engine* e, const CSkeleton& c, usolver_skeleton* out) {
  const auto& s = c.def;
  out->joint_count = static_cast<std::uint32_t>(s.joint_names.size());
  out->joint_names = c.joint_names.data();
  out->parents = s.parents.data();
  out->rest_offsets = c.rest_offsets.data();
  out->profile = s.profile.c_str();
  out->length_unit = s.length_unit.c_str();
  out->up_axis = s.up_axis.c_str();
  out->handedness = s.handedness.c_str();
  out->solver = e->engine->info().solver.c_str();
  out->model = e->engine->info().model.c_str();
  out->window_frames = e->engine->window_frames();
}

usolver_result get_skeleton(const usolver_engine* e, usolver_skeleton* out) {
  if (!e || !out) return fail(USOLVER_ERROR_ARGUMENT, "get_skeleton: engine or output is NULL");
  fill_skeleton(e, e->skeleton, out);
  return USOLVER_OK;
}

usolver_result get_subject_skeleton(usolver_engine* e, const char* subject, usolver_skeleton* out) {
  return guarded([&]() -> usolver_result {
    if (!e || !subject || !out) return fail(USOLVER_ERROR_ARGUMENT, "get_subject_skeleton: engine, subject or output is NULL");
    std::lock_guard<std::mutex> lock(e->subject_skeletons_mutex);
    CSkeleton& c = e->subject_skeletons[subject];
    c.set(e->engine->skeleton(subject));
    fill_skeleton(e, c, out);
    return USOLVER_OK;
  });
}

usolver_result get_calibration(const usolver_engine* e, const char* subject, usolver_calibration* out) {
  return guarded([&]() -> usolver_result {
    if (!e || !subject || !out) return fail(USOLVER_ERROR_ARGUMENT, "get_calibration: engine, subject or output is NULL");
    if (out->struct_size < c_abi::calibration_size_v3)
      return fail(USOLVER_ERROR_ARGUMENT, "get_calibration: struct_size is " + std::to_string(out->struct_size) + ", expected " +
                                              std::to_string(sizeof(usolver_calibration)));
    const SubjectCalibration c = e->engine->calibration(subject);
    out->state = static_cast<std::int32_t>(c.state);
    out->updates = c.updates;
    out->rms_mm = c.rms_mm;
    out->seconds = c.seconds;
    if (out->struct_size >= sizeof(usolver_calibration)) {
      const std::size_t n = std::min(c.reason.size(), sizeof out->reason - 1);
      std::memcpy(out->reason, c.reason.data(), n);
      out->reason[n] = '\0';
    }
    return USOLVER_OK;
  });
}

usolver_result freeze_calibration(usolver_engine* e, const char* subject) {
  return guarded([&]() -> usolver_result {
    if (!e || !subject) return fail(USOLVER_ERROR_ARGUMENT, "freeze_calibration: engine or subject is NULL");
    if (!e->engine->freeze_calibration(subject))
      return fail(USOLVER_ERROR_ARGUMENT, std::string("freeze_calibration: no calibration of subject '") + printable(subject) + "'");
    return USOLVER_OK;
  });
}

usolver_result set_actor(usolver_engine* e, const char* subject, const char* path) {
  return guarded([&]() -> usolver_result {
    if (!e || !subject || !*subject || !path) return fail(USOLVER_ERROR_ARGUMENT, "set_actor: engine, subject or path is NULL or empty");
    e->engine->set_actor(subject, fit::load_actor(path));  // a bad file: BadInputError, USOLVER_ERROR_MODEL
    return USOLVER_OK;
  });
}

std::uint32_t marker_slot_count(const usolver_engine* e) {
  return e ? static_cast<std::uint32_t>(e->engine->marker_slots().size()) : 0;
}

const char* marker_slot(const usolver_engine* e, std::uint32_t slot) {
  if (!e || slot >= e->engine->marker_slots().size()) return nullptr;
  return e->engine->marker_slots()[slot].c_str();
}

usolver_counters counters_of(const usolver_engine& e) {
  const auto c = e.engine->counters();
  usolver_counters out{};
  out.struct_size = sizeof(usolver_counters);
#define USOLVER_TO_C(name, c_name, meaning) out.c_name = c.name;
  USOLVER_ENGINE_COUNTERS(USOLVER_TO_C)
#undef USOLVER_TO_C
  out.rejected_frames += e.rejected_frames.load();  // refused here, before the engine saw them
  return out;
}

usolver_result get_counters(const usolver_engine* e, usolver_counters* out) {
  if (!e || !out) return fail(USOLVER_ERROR_ARGUMENT, "get_counters: engine or output is NULL");
  if (out->struct_size < c_abi::counters_size_v2)  // ABI 2's; a larger one is filled as far as it and this ABI go
    return fail(USOLVER_ERROR_ARGUMENT, "get_counters: struct_size is " + std::to_string(out->struct_size) + ", expected " +
                                            std::to_string(sizeof(usolver_counters)) + " (or ABI 2's " +
                                            std::to_string(c_abi::counters_size_v2) + ")");
  const auto size = out->struct_size;
  const usolver_counters c = counters_of(*e);
  std::memcpy(static_cast<void*>(out), &c, std::min<std::size_t>(size, sizeof c));
  out->struct_size = size;
  return USOLVER_OK;
}

// ABI 1's usolver_pose: the same fields without struct_size.
struct pose_v1 {
  char subject[USOLVER_SUBJECT_CAPACITY];
  std::int64_t frame_number;
  std::uint64_t capture_time_ns, receive_time_ns, solve_start_ns;
  std::uint32_t lookahead_frames;
  std::uint8_t has_timecode;
  usolver_timecode timecode;
  float quality;
  std::uint32_t joint_count, joint_capacity;
  usolver_joint_pose* joints;
  float* confidence;
};

// Runs an ABI 2 take on an ABI 1 host's pose.
template <typename Take>
usolver_result take_v1(usolver_pose* out_v1, Take take) {
  if (!out_v1) return take(nullptr);
  auto& v1 = *reinterpret_cast<pose_v1*>(out_v1);
  usolver_pose v2{};
  v2.struct_size = sizeof v2;
  v2.joint_capacity = v1.joint_capacity;
  v2.joints = v1.joints;
  v2.confidence = v1.confidence;
  const auto r = take(&v2);
  if (r != USOLVER_OK) return r;
  std::memcpy(v1.subject, v2.subject, sizeof v1.subject);
  v1.frame_number = v2.frame_number;
  v1.capture_time_ns = v2.capture_time_ns;
  v1.receive_time_ns = v2.receive_time_ns;
  v1.solve_start_ns = v2.solve_start_ns;
  v1.lookahead_frames = v2.lookahead_frames;
  v1.has_timecode = v2.has_timecode;
  v1.timecode = v2.timecode;
  v1.quality = v2.quality;
  v1.joint_count = v2.joint_count;
  return r;
}

usolver_result take_next_pose_v1(usolver_engine* e, std::int32_t timeout_ms, usolver_pose* out) {
  return take_v1(out, [&](usolver_pose* p) { return take_next_pose(e, timeout_ms, p); });
}
usolver_result take_latest_pose_v1(usolver_engine* e, const char* subject, usolver_pose* out) {
  return take_v1(out, [&](usolver_pose* p) { return take_latest_pose(e, subject, p); });
}

// ABI 1's usolver_counters is ABI 2's run of totals from frames_in to rejected_frames, without
// struct_size before it or anything after it: copied as that run, not field by field.
constexpr std::size_t counters_v1_begin = offsetof(usolver_counters, frames_in);
constexpr std::size_t counters_v1_size = offsetof(usolver_counters, source_restarts) - counters_v1_begin;
static_assert(counters_v1_size == 11 * sizeof(std::uint64_t), "ABI 1's usolver_counters held 11 totals");

usolver_result get_counters_v1(const usolver_engine* e, usolver_counters* out_v1) {
  if (!e || !out_v1) return fail(USOLVER_ERROR_ARGUMENT, "get_counters: engine or output is NULL");
  const auto c = counters_of(*e);
  std::memcpy(static_cast<void*>(out_v1), reinterpret_cast<const char*>(&c) + counters_v1_begin, counters_v1_size);
  return USOLVER_OK;
}

const char* version() { return USOLVER_VERSION; }
const char* last_error() { return last_error_message.c_str(); }

const usolver_api api_v3 = {
    3, sizeof(usolver_api), version, c_abi::default_options, create, destroy,
    push_frame, take_next_pose, take_latest_pose, flush, get_skeleton, marker_slot_count,
    marker_slot, get_counters, last_error, get_subject_skeleton, get_calibration, freeze_calibration, set_actor,
};
const usolver_api api_v2 = {
    2, c_abi::api_size_v2, version, c_abi::default_options, create, destroy,
    push_frame, take_next_pose, take_latest_pose, flush, get_skeleton, marker_slot_count,
    marker_slot, get_counters, last_error, nullptr, nullptr, nullptr, nullptr,  // ABI 3's calls: past its struct_size
};
const usolver_api api_v1 = {
    1, c_abi::api_size_v2, version, c_abi::default_options, create, destroy,
    push_frame, take_next_pose_v1, take_latest_pose_v1, flush, get_skeleton, marker_slot_count,
    marker_slot, get_counters_v1, last_error, nullptr, nullptr, nullptr, nullptr,  // ABI 3's calls: past its struct_size
};
static_assert(USOLVER_ABI_VERSION == 3, "a new ABI version needs its table here");

}  // namespace

std::string usolver::c_abi::options_problem(const usolver_options& o) {
  // Sane maxima: each thread, frame and pose slot and subject costs memory up front.
  for (auto problem : {out_of_range("threads", o.threads, 1, 64), out_of_range("frames_in_flight", o.frames_in_flight, 1, 65536),
                       out_of_range("poses_queued", o.poses_queued, 1, 65536), out_of_range("max_subjects", o.max_subjects, 1, 1024),
                       out_of_range("calibration_nice", o.calibration_nice, 0, 19),
                       out_of_range("refine_with_actor", o.refine_with_actor, 0, 1)})
    if (!problem.empty()) return problem;
  if (!(o.calibration_freeze_s >= 0 && o.calibration_freeze_s <= 1e6))
    return "options.calibration_freeze_s is " + std::to_string(o.calibration_freeze_s) + ", expected 0..1e6 seconds";
  if (!(o.subject_timeout_s >= 0 && o.subject_timeout_s <= 1e6))
    return "options.subject_timeout_s is " + std::to_string(o.subject_timeout_s) + ", expected 0..1e6 seconds";
  if (!(o.max_marker_distance_mm >= 0 && o.max_marker_distance_mm <= 1e9f))
    return "options.max_marker_distance_mm is " + std::to_string(o.max_marker_distance_mm) + ", expected 0..1e9 mm";
  return {};
}

// usolver_get_api: c_api_entry.cpp
const usolver_api* usolver::c_abi::working_api(std::uint32_t abi_version) {
  return abi_version == 1 ? &api_v1 : abi_version == 2 ? &api_v2 : &api_v3;
}
