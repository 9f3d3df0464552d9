#pragma once
// Solving a whole take with a model, in the two protocols usolver-eval reports and usolver-solve
// offers: offline (whole windows) and live (each frame from the window that ends at it).
#include <string>
#include <vector>

#include "usolver/motion/marker_trajectories.hpp"
#include "usolver/network/usolver_model.hpp"

namespace usolver::network {

enum class Protocol {
  offline,  ///< consecutive windows of T frames (the last one aligned to the take's end)
  live,     ///< frame t from the window of frames t-T+1 .. t, as the live pipeline sees it
};

/// The capture's markers in the model's slot order (labels matched ignoring case and any
/// "subject:" prefix). Slots the capture lacks are never observed; their names go to `missing`.
motion::MarkerTrajectories to_model_slots(const motion::MarkerTrajectories& capture,
                                          const std::vector<std::string>& slots, std::vector<std::string>* missing);

/// Solves every frame of `slotted` (already in the model's slot order): frames * J * 9 in the
/// window Y layout (6D of R_WJ, p_WJ in mm). Frames before the first full window are padded with
/// unobserved frames. `batch` windows go through the network at once.
std::vector<float> solve_take(UsolverModel& model, const motion::MarkerTrajectories& slotted, Protocol protocol,
                              int batch = 16);

}  // namespace usolver::network
