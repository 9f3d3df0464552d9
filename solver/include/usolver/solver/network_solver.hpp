#pragma once
#include <memory>
#include <string>

#include "usolver/solver/pose_solver.hpp"

namespace usolver {

/// U-Solver behind the PoseSolver interface: runs the model on the latest window and reports the
/// target frame's joints. Throws BadInputError for a model file it cannot use.
std::unique_ptr<PoseSolver> make_network_solver(const std::string& model_path, int threads = 1);

/// The shipped default model (solver/models/usolver-cmu41.safetensors in the source tree).
std::string default_model_path();

}  // namespace usolver
