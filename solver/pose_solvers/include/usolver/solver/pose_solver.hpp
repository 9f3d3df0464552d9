#pragma once
#include <memory>
#include <string>
#include <vector>

#include "usolver/solver/marker_window.hpp"
#include "usolver/solver/solver_stream.hpp"
#include "usolver/wire/pose_frame.hpp"
#include "usolver/wire/skeleton_definition.hpp"

namespace usolver {

/// What a solver is, for logs, Status messages and SkeletonDefinition.solver.
struct SolverInfo {
  std::string name;         ///< e.g. "cluster"
  std::string model;        ///< model file or profile it runs
  std::string description;  ///< one line a person can read
};

/// The solve stage's plug-in interface. A solver owns its workspace; one instance is used by one
/// thread at a time. solve() is on the hot path and never throws; the cluster solver and the
/// streaming model's streams also never allocate in steady state once `out` has been sized by a
/// first call (tested), while a window model's solve allocates inside LibTorch.
class PoseSolver {
 public:
  virtual ~PoseSolver() = default;
  virtual const SolverInfo& info() const = 0;
  /// Marker slots the window must be laid out in (the profile's marker names).
  virtual const std::vector<std::string>& marker_slots() const = 0;
  /// Window length T in frames the solver wants.
  virtual int window_frames() const = 0;
  /// The skeleton poses are expressed in; `subject` and `version` are filled by the pipeline.
  virtual const SkeletonDefinition& skeleton() const = 0;
  /// Solves frame `target` (0-based index into the window; frames after it are lookahead) and
  /// writes out.joints, out.confidence and out.quality. False if nothing could be solved.
  virtual bool solve(const MarkerWindow& window, int target, PoseFrame& out) noexcept = 0;
  /// A streaming solver (a causal model) returns one subject's stream here, and the pipeline then
  /// feeds it every frame instead of solving windows; window solvers return nullptr.
  virtual std::unique_ptr<SolverStream> open_stream() const { return nullptr; }
  /// True when every pose it writes is already forward kinematics of its rotations on its
  /// skeleton's bones (or, once given one, its actor's): a kinematic fit. The engine fits the
  /// others' poses onto those bones before publishing them (RigidOutput).
  virtual bool publishes_rigid_pose() const { return false; }
};

}  // namespace usolver
