#pragma once
#include <memory>

#include "usolver/solver/marker_profile.hpp"
#include "usolver/solver/pose_solver.hpp"

namespace usolver {

/// A classical marker-cluster solver, no learning: each joint centre is a fixed weighted blend
/// of markers (a marker not seen this frame holds its last position in the window), and each
/// joint frame is aimed along its bone. Approximate by design; it is the solver usolver-live
/// runs until the U-Solver network is built, and it says so in every SkeletonDefinition.
std::unique_ptr<PoseSolver> make_cluster_solver(MarkerProfile profile, int window_frames = 64);

}  // namespace usolver
