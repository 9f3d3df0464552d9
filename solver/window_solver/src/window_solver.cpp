// libusolver_window.so: U-Solver's window models behind the PoseSolver interface. It is the only
// part of the live path that needs LibTorch, so it lives in its own module, loaded by
// load_window_solver (window_solver_module.hpp) when a host asks for a window model: a host that
// runs the streaming model ships no LibTorch.
#include <cstdio>
#include <new>

#include "usolver/core/errors.hpp"
#include "usolver/core/rate_limited_log.hpp"
#include "usolver/network/usolver_model.hpp"
#include "usolver/solver/detail/network_pose.hpp"
#include "usolver/solver/window_solver_module.hpp"

namespace usolver {
namespace {

using detail::observed_fraction;
using detail::PoseWriter;

class NetworkSolver final : public PoseSolver {
 public:
  NetworkSolver(network::UsolverModel model, const std::string& path)
      : model_(std::move(model)),
        info_{"usolver", path, detail::describe(model_.info().config)},
        skeleton_(detail::skeleton_of(model_.info())),
        writer_(skeleton_.parents) {
    y_.resize(static_cast<std::size_t>(model_.frames()) * model_.info().config.joints * 9);
  }
  const SolverInfo& info() const override { return info_; }
  const std::vector<std::string>& marker_slots() const override { return model_.info().markers; }
  int window_frames() const override { return model_.frames(); }
  const SkeletonDefinition& skeleton() const override { return skeleton_; }

  bool solve(const MarkerWindow& w, int target, PoseFrame& out) noexcept override {
    const int J = model_.info().config.joints, T = model_.frames();
    if (w.frames != T || w.markers != static_cast<int>(marker_slots().size()) || target < 0 || target >= T) {
      try {  // the engine never builds such a window; another host might
        wrong_size_.warn("window solver: refused a window of " + std::to_string(w.frames) + " frames x " + std::to_string(w.markers) +
                         " markers, target " + std::to_string(target) + "; " + model_.info().config.architecture + " model " +
                         info_.model + " takes " + std::to_string(T) + " x " + std::to_string(marker_slots().size()));
      } catch (...) {
      }
      return false;
    }
    try {
      model_.solve(1, w.positions_mm, w.observed, y_.data());
    } catch (...) {
      return false;
    }
    writer_.write(&y_[static_cast<std::size_t>(target) * J * 9], observed_fraction(&w.observed[target * w.markers], w.markers), out);
    return true;
  }

 private:
  network::UsolverModel model_;
  SolverInfo info_;
  SkeletonDefinition skeleton_;
  PoseWriter writer_;
  std::vector<float> y_;
  RateLimitedLog wrong_size_;
};

}  // namespace
}  // namespace usolver

extern "C" __attribute__((visibility("default"))) int usolver_window_solver_create(
    const char* model_path, int threads, usolver::PoseSolver** out, char* error, std::size_t error_size) noexcept {
  using namespace usolver;
  *out = nullptr;
  try {
    network::configure_torch(threads);
    *out = new NetworkSolver(network::UsolverModel::load(model_path), model_path);
    return window_module_ok;
  } catch (const BadInputError& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return window_module_bad_input;
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return window_module_failed;
  }
}
