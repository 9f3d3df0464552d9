#pragma once
#include "usolver/wire/pose_frame.hpp"

namespace usolver::fit {
struct Actor;
}

namespace usolver {

/// One subject's state in a streaming solver (PoseSolver::open_stream): it is fed every frame in
/// order and solves each as it arrives, from what it kept of the earlier ones. One thread at a time.
class SolverStream {
 public:
  virtual ~SolverStream() = default;
  /// Solves the next frame. positions_mm: markers * 3 positions p_WM (mm, world frame W, the
  /// solver's slot order; unobserved ones are ignored); observed: markers (1 = measured). Writes
  /// out.joints, out.confidence and out.quality. Never throws; allocates nothing once `out` is sized.
  virtual bool push(const float* positions_mm, const std::uint8_t* observed, PoseFrame& out) noexcept = 0;
  /// Forgets the past: the next frame starts a new stream (a restarted capture or take).
  virtual void reset() noexcept = 0;
  /// Solves the following frames as this actor (a calibrated body). False when the solver
  /// cannot use one (a network infers the actor from the markers). Called between pushes.
  virtual bool use_actor(const fit::Actor&) { return false; }
};

}  // namespace usolver
