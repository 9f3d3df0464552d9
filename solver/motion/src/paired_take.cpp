#include "usolver/motion/paired_take.hpp"

#include <algorithm>
#include <string>

#include "usolver/motion/motion_library.hpp"
#include "usolver/core/errors.hpp"

namespace usolver::motion {

int solve_to_capture_shift(const Take& solve, std::int64_t capture_first_frame, std::int64_t solve_start) {
  // Motion frame 0 is the solve's frame first_frame, which is capture frame solve_start + first_frame - 1.
  return static_cast<int>(solve_start + solve.motion.first_frame - 1 - capture_first_frame);
}

PairedTake pair_capture_with_solve(const MarkerTrajectories& capture, std::int64_t capture_first_frame,
                                   const Take& solve, SkeletonProfile profile, std::int64_t solve_start) {
  profile.bind(solve.skeleton);
  const ProfileTake truth = to_profile_take(solve, profile);
  PairedTake p;
  p.first = solve_to_capture_shift(solve, capture_first_frame, solve_start);
  const int count = std::min(truth.frame_count(), capture.frame_count - p.first);
  if (p.first < 0 || count <= 0)
    throw BadInputError("the solve (its frame 1 at capture frame " + std::to_string(solve_start) +
                        ") shares no frame with the capture (frames " + std::to_string(capture_first_frame) + " .. " +
                        std::to_string(capture_first_frame + capture.frame_count - 1) + ")");
  const auto M = static_cast<std::size_t>(capture.marker_count());
  const auto begin = static_cast<std::size_t>(p.first), end = begin + static_cast<std::size_t>(count);
  p.markers = {capture.labels, count,
               {capture.positions_mm.begin() + static_cast<std::ptrdiff_t>(begin * M * 3),
                capture.positions_mm.begin() + static_cast<std::ptrdiff_t>(end * M * 3)},
               {capture.valid.begin() + static_cast<std::ptrdiff_t>(begin * M),
                capture.valid.begin() + static_cast<std::ptrdiff_t>(end * M)}};
  p.truth = profile_joint_values(truth, 0, count);
  return p;
}

}  // namespace usolver::motion
