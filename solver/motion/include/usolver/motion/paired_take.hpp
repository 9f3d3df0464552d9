#pragma once
// A capture paired with a solve of the same take (e.g. real Vicon markers and the Vicon solve),
// for scoring a solver against it.
#include <cstdint>
#include <vector>

#include "usolver/motion/motion_clip.hpp"
#include "usolver/motion/marker_trajectories.hpp"
#include "usolver/motion/skeleton_profile.hpp"

namespace usolver::motion {

struct PairedTake {
  int first = 0;                 ///< index in the capture of the first paired frame
  MarkerTrajectories markers;    ///< the capture's paired frames
  std::vector<float> truth;      ///< the solve on them: frames * joints * 9 (window Y layout)
  int frames() const { return markers.frame_count; }
};

/// Solve frame f (0-based) pairs with capture frame f + this (0-based in the capture), when the
/// solve's frame 1 is capture frame number `solve_start` and the capture starts at `capture_first_frame`.
int solve_to_capture_shift(const Take& solve, std::int64_t capture_first_frame, std::int64_t solve_start);

/// Pairs capture frames with the solve's frames, reduced to `profile` (bound to the solve's
/// skeleton here). `solve_start` is the capture frame number of the solve's frame 1 (the CMU
/// captures: 40); `capture_first_frame` the capture's own first frame number. Throws
/// BadInputError when the two share no frame.
PairedTake pair_capture_with_solve(const MarkerTrajectories& capture, std::int64_t capture_first_frame,
                                   const Take& solve, SkeletonProfile profile, std::int64_t solve_start);

}  // namespace usolver::motion
