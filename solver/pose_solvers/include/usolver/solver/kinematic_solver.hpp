#pragma once
// The kinematic fit ("ik") behind the PoseSolver interface: a streaming solver whose subjects'
// streams each track with their own body, the actor calibrated online or given (use_actor).
#include <memory>
#include <string>

#include "usolver/solver/pose_solver.hpp"

namespace usolver {

/// The skeleton (joints, parents, reference bones) and marker slots of the model file at
/// `model_path` (torch-free: its metadata only), with the marker layout model at `layout_path`
/// as the starting body. Throws BadInputError naming a file it cannot use.
std::unique_ptr<PoseSolver> make_kinematic_solver(const std::string& model_path, const std::string& layout_path);

}  // namespace usolver
