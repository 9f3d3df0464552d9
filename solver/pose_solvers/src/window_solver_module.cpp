#include "usolver/solver/window_solver_module.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <mutex>
#include <stdexcept>

#include "usolver/core/data_dir.hpp"
#include "usolver/core/errors.hpp"

namespace usolver {

std::string window_solver_module_path() {
  const std::string dir = binary_dir(), name = "/libusolver_window.so";
  if (access((dir + name).c_str(), R_OK) == 0) return dir + name;
  return dir + "/../lib" + name;  // a tool or test in bin/, the module in lib/
}

std::unique_ptr<PoseSolver> load_window_solver(const std::string& model_path, int threads) {
  // Loaded once and never unloaded: the solvers it makes run its code until the process ends.
  static std::once_flag once;
  static WindowSolverCreate create = nullptr;
  static std::string load_error;
  std::call_once(once, [] {
    const auto path = window_solver_module_path();
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      load_error = dlerror();
      return;
    }
    create = reinterpret_cast<WindowSolverCreate>(dlsym(module, "usolver_window_solver_create"));
    if (!create) load_error = path + ": no usolver_window_solver_create";
  });
  if (!create)
    throw BadInputError(model_path + " is a window model, which runs in libusolver_window.so (LibTorch), and that "
                        "module could not be loaded (" + load_error + "); install it beside libusolver.so, or run a "
                        "streaming model (usolver-cmu41-stream)");
  PoseSolver* solver = nullptr;
  char error[512] = "";
  const int r = create(model_path.c_str(), threads, &solver, error, sizeof error);
  if (r == window_module_bad_input) throw BadInputError(error);
  if (r != window_module_ok || !solver) throw std::runtime_error(error[0] ? error : "the window solver module failed");
  return std::unique_ptr<PoseSolver>(solver);
}

}  // namespace usolver
