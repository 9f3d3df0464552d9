#pragma once
// Window models live in libusolver_window.so (LibTorch), loaded only when one is asked for, so
// that libusolver.so and the hosts that run the streaming model link no LibTorch.
#include <cstddef>
#include <memory>
#include <string>

#include "usolver/solver/pose_solver.hpp"

namespace usolver {

/// The module's one entry point, `usolver_window_solver_create`: 0 with *out set, or one of the
/// failures with a message in `error`.
enum WindowModuleResult : int { window_module_ok = 0, window_module_bad_input = 1, window_module_failed = 2 };
using WindowSolverCreate = int (*)(const char* model_path, int threads, PoseSolver** out, char* error,
                                   std::size_t error_size) noexcept;

/// The module file this binary loads: libusolver_window.so beside it, or in ../lib from bin/.
std::string window_solver_module_path();

/// A window model's solver from the module; throws BadInputError naming the model file (a file
/// it cannot use) or the module (not installed), std::runtime_error otherwise.
std::unique_ptr<PoseSolver> load_window_solver(const std::string& model_path, int threads);

}  // namespace usolver
