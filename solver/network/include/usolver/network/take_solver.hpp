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

/// Solves every frame of `slotted` (already in the model's slot order): frames * J * 9 in the
/// window Y layout (6D of R_WJ, p_WJ in mm). Window models: frames before the first full window
/// are padded with unobserved frames; `batch` windows go through the network at once. Causal
/// models: the take is one stream in both protocols (solve_stream), on `threads` threads. An
/// actor model solves it as `actor` (nullptr: its template actor).
std::vector<float> solve_take(UsolverModel& model, const motion::MarkerTrajectories& slotted, Protocol protocol,
                              int batch = 16, int threads = 1, const ActorOffsets* actor = nullptr);

/// A causal model over a whole take as the live pipeline streams it, frame by frame. With several
/// threads each solves a stretch of the take, warmed up on the receptive field's frames before it,
/// which gives the single stream's numbers (unless a frame with no marker at all falls right
/// before a stretch: its anchor would be the previous frame's).
std::vector<float> solve_stream(const StreamingModel& model, const motion::MarkerTrajectories& slotted, int threads = 1,
                                const ActorOffsets* actor = nullptr);

}  // namespace usolver::network
