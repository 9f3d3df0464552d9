#pragma once
#include <map>
#include <memory>

#include "usolver/fit/actor.hpp"
#include "usolver/plugin/online_calibration.hpp"

#include "usolver/plugin/engine.hpp"
#include "usolver/solver/pose_solver.hpp"
#include "usolver/wire/output_profile.hpp"

namespace usolver {

struct EngineOptions {
  OutputProfile profile = OutputProfile::raw;
  int lookahead_frames = 0;   ///< solve frame newest - k (k frame periods later); 0 = causal;
                              ///< ignored (with a warning) by a streaming solver
  int frames_in_flight = 512; ///< bound on frames pushed but not yet admitted by the solve thread
  int poses_queued = 256;     ///< bound on solved poses not yet taken; the oldest goes first
  int max_subjects = 16;      ///< subjects solved at once; frames of others are refused and counted
  /// A subject with no frame for this many seconds is dropped: its slot is free for another name,
  /// its window, stream, calibration and skeleton are gone (counted: subjects_dropped). 0 = never.
  double subject_timeout_s = 5;
  /// A marker farther than this from the world origin (mm) is treated as missing and counted
  /// (out_of_range): no capture volume is 20 m across, and one wild marker must not fling the
  /// skeleton kilometres. 0 = no limit.
  float max_marker_distance_mm = 20'000;
  /// Calibrate each subject's actor from its stream (needs the solver's markers to be the shipped
  /// layout's); a subject in `actors` is solved with that actor instead.
  bool online_calibration = true;
  /// A network's pose refined against its frame's markers on the subject's actor once it has one
  /// (RigidOutput), as usolver-solve's default is; false: only made rigid on the actor's bones.
  bool refine_with_actor = true;
  OnlineCalibrationOptions calibration;
  std::map<std::string, fit::Actor> actors;
};

/// The solving engine in this process: push() maps labels onto the solver's slots and queues the
/// frame; a solve thread keeps each subject's ring of the last T frames, solves the newest window
/// (latest wins when it falls behind) or, with a streaming solver, feeds the subject's stream every
/// frame and solves each, converts to the output profile and queues the pose.
/// A new actor (calibrated online or given) goes to the subject's stream when the solver can use
/// one (ik) and into the subject's SkeletonDefinition (its bones; a new version) for every solver.
/// Never throws after construction; bad frames are counted and logged, rate-limited.
class SolveEngine final : public Engine {
 public:
  SolveEngine(std::unique_ptr<PoseSolver> solver, EngineOptions options);
  ~SolveEngine() override;  ///< stops the solve thread; queued frames are dropped
  SolveEngine(const SolveEngine&) = delete;
  SolveEngine& operator=(const SolveEngine&) = delete;

  void push(const MarkerFrame& frame, std::uint64_t receive_time_ns) override;
  bool take_next(PoseFrame& out, std::chrono::milliseconds timeout) override;
  /// The newest solved pose of `subject` not yet taken; older queued ones of it are discarded.
  bool take_latest(const std::string& subject, PoseFrame& out);
  void flush() override;
  SkeletonDefinition skeleton(const std::string& subject) const override;
  EngineCounters counters() const override;
  SubjectCalibration calibration(const std::string& subject) const override;
  bool freeze_calibration(const std::string& subject) override;
  /// Solves `subject` with `actor` from its next frame on (nothing is calibrated for it). Throws
  /// BadInputError when the actor is not in the solver's skeleton.
  void set_actor(const std::string& subject, fit::Actor actor);
  const EngineInfo& info() const override;
  bool failed() const noexcept override;
  /// The marker labels the solver wants, in slot order.
  const std::vector<std::string>& marker_slots() const;
  int window_frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
