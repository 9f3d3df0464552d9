#pragma once
#include <memory>

#include "usolver/solver/marker_profile.hpp"
#include "usolver/solver/pose_solver.hpp"

namespace usolver {

/// A classical marker-cluster solver, no learning: each joint centre is a fixed weighted blend
/// of markers (a marker not seen this frame holds its last position in the window), and each
/// joint frame is aimed along its bone. Approximate by design: a cheap fallback and the solver
/// the pipeline's own tests run (usolver-live --solver cluster); every SkeletonDefinition it
/// describes names it.
std::unique_ptr<PoseSolver> make_cluster_solver(MarkerProfile profile, int window_frames = 64);

}  // namespace usolver
