#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include "usolver/plugin/engine_counters.hpp"
#include "usolver/plugin/subject_calibration.hpp"
#include "usolver/wire/marker_frame.hpp"
#include "usolver/wire/pose_frame.hpp"
#include "usolver/wire/skeleton_definition.hpp"

namespace usolver {

/// Which solver an engine runs, for logs, Status messages and SkeletonDefinition.solver.
struct EngineInfo {
  std::string solver;       ///< e.g. "usolver" or "cluster"
  std::string model;        ///< the model or marker profile file it runs
  std::string description;  ///< one line a person can read
};

/// What the live pipeline needs from a solving engine: frames in, poses out, in the output
/// profile chosen at creation. SolveEngine runs one in this process; PluginEngine runs one through
/// libusolver.so's C ABI. push() is called by one thread; the rest from any thread.
class Engine {
 public:
  virtual ~Engine() = default;
  /// Queues one frame; receive_time_ns = host clock (ns since Unix epoch) when it arrived.
  virtual void push(const MarkerFrame& frame, std::uint64_t receive_time_ns) = 0;
  /// The oldest solved pose not yet taken; false when none came within `timeout`.
  virtual bool take_next(PoseFrame& out, std::chrono::milliseconds timeout) = 0;
  /// Returns once every frame pushed so far is solved (or counted as skipped).
  virtual void flush() = 0;
  /// The hierarchy `subject`'s poses index into, in the output profile, with `subject` and
  /// `version` set: its calibrated actor's bones once it has one (a new actor, a new version).
  virtual SkeletonDefinition skeleton(const std::string& subject) const = 0;
  virtual EngineCounters counters() const = 0;
  /// Where `subject`'s actor calibration stands (State::none for a subject it does not know).
  virtual SubjectCalibration calibration(const std::string& subject) const = 0;
  /// Stops refining `subject`'s calibration (it keeps the newest actor); false when unknown.
  virtual bool freeze_calibration(const std::string& subject) = 0;
  virtual const EngineInfo& info() const = 0;
  /// True once the engine can no longer solve (its solve thread stopped on an error); it then
  /// says why in the log. Pushing on is harmless, but no pose will come.
  virtual bool failed() const noexcept = 0;
};

}  // namespace usolver
