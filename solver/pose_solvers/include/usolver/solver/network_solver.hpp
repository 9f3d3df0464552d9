#pragma once
#include <memory>
#include <string>

#include "usolver/solver/pose_solver.hpp"

namespace usolver {

/// U-Solver behind the PoseSolver interface. A window model runs on the latest window and reports
/// the target frame's joints; a causal model (usolver-train --causal) is a streaming solver
/// (open_stream) that solves every frame as it arrives. Throws BadInputError for a model file it
/// cannot use. `threads`: LibTorch's intra-op threads (window models; a stream runs on its caller).
std::unique_ptr<PoseSolver> make_network_solver(const std::string& model_path, int threads = 1);

/// A causal model conditioned on the actor (usolver-train --causal --actor): each subject's stream
/// solves as its actor once it has one (SolverStream::use_actor), as the template before. Throws
/// BadInputError for any other model file.
std::unique_ptr<PoseSolver> make_actor_network_solver(const std::string& model_path);

/// The shipped default model (solver/models/usolver-cmu41.safetensors in the source tree).
std::string default_model_path();
/// The shipped streaming model (solver/models/usolver-cmu41-stream.safetensors), causal.
std::string default_streaming_model_path();
/// The shipped actor model (solver/models/usolver-cmu41-actor.safetensors), causal.
std::string default_actor_model_path();

}  // namespace usolver
