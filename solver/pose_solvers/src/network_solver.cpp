#include "usolver/solver/network_solver.hpp"

#include "usolver/core/data_dir.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/solver/detail/network_pose.hpp"
#include "usolver/solver/window_solver_module.hpp"

namespace usolver {
namespace {

using detail::observed_fraction;
using detail::PoseWriter;

class NetworkStream final : public SolverStream {
 public:
  NetworkStream(std::shared_ptr<const network::StreamingModel> model, const SkeletonDefinition& skeleton)
      : model_(std::move(model)), state_(*model_), writer_(skeleton.parents), y_(model_->info().config.joints * 9) {}
  bool push(const float* positions_mm, const std::uint8_t* observed, PoseFrame& out) noexcept override {
    network::solve_next_frame(*model_, state_, positions_mm, observed, y_.data());
    writer_.write(y_.data(), observed_fraction(observed, model_->info().config.markers), out);
    return true;
  }
  void reset() noexcept override { state_.reset(); }

 private:
  std::shared_ptr<const network::StreamingModel> model_;
  network::StreamState state_;
  PoseWriter writer_;
  std::vector<float> y_;
};

// A causal model: every subject's stream shares the weights; window solves replay the window
// through a scratch stream (the same numbers as the network over that window).
class StreamingNetworkSolver final : public PoseSolver {
 public:
  StreamingNetworkSolver(network::StreamingModel model, const std::string& path)
      : model_(std::make_shared<const network::StreamingModel>(std::move(model))),
        info_{"usolver", path, detail::describe(model_->info().config)},
        skeleton_(detail::skeleton_of(model_->info())),
        scratch_(model_, skeleton_) {}
  const SolverInfo& info() const override { return info_; }
  const std::vector<std::string>& marker_slots() const override { return model_->info().markers; }
  int window_frames() const override { return model_->info().config.frames; }
  const SkeletonDefinition& skeleton() const override { return skeleton_; }
  std::unique_ptr<SolverStream> open_stream() const override { return std::make_unique<NetworkStream>(model_, skeleton_); }

  bool solve(const MarkerWindow& w, int target, PoseFrame& out) noexcept override {
    if (w.markers != static_cast<int>(marker_slots().size()) || target < 0 || target >= w.frames) return false;
    scratch_.reset();
    for (int t = 0; t <= target; ++t) scratch_.push(w.position(t, 0), &w.observed[t * w.markers], out);
    return true;
  }

 private:
  std::shared_ptr<const network::StreamingModel> model_;
  SolverInfo info_;
  SkeletonDefinition skeleton_;
  NetworkStream scratch_;
};

}  // namespace

std::unique_ptr<PoseSolver> make_network_solver(const std::string& model_path, int threads) {
  if (network::StreamingModel::is_causal_model(model_path))
    return std::make_unique<StreamingNetworkSolver>(network::StreamingModel::load(model_path), model_path);
  return load_window_solver(model_path, threads);  // LibTorch, in its own module
}

std::string default_model_path() { return data_path("models/usolver-cmu41.safetensors"); }
std::string default_streaming_model_path() { return data_path("models/usolver-cmu41-stream.safetensors"); }

}  // namespace usolver
