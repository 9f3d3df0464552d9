#include "usolver/solver/network_solver.hpp"

#include "usolver/core/errors.hpp"
#include "usolver/fit/actor.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/network/shipped_models.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/solver/detail/network_pose.hpp"
#include "usolver/solver/window_solver_module.hpp"

namespace usolver {
namespace {

using detail::observed_fraction;
using detail::PoseWriter;

// An actor model's template body (the shipped layout's markers and joints, the model's own
// template offsets): where an actor lacks a marker, its stream keeps the template's placement.
std::shared_ptr<const fit::KinematicBody> actor_template(const network::ModelInfo& info) {
  if (!info.config.actor) return nullptr;
  const motion::MarkerLayout layout = motion::load_marker_layout(motion::default_marker_layout_path());
  if (layout.names() != info.markers) return nullptr;  // use_actor says so
  auto body = std::make_shared<fit::KinematicBody>(fit::template_body(info.joints, info.parents, info.rest_offsets_mm, layout));
  for (std::size_t m = 0; m < body->marker_mm.size(); ++m)
    body->marker_mm[m] = fit::Vec3(info.actor_marker_offsets_mm[m * 3], info.actor_marker_offsets_mm[m * 3 + 1], info.actor_marker_offsets_mm[m * 3 + 2]);
  return body;
}

class NetworkStream final : public SolverStream {
 public:
  NetworkStream(std::shared_ptr<const network::StreamingModel> model, std::shared_ptr<const fit::KinematicBody> templ,
                const SkeletonDefinition& skeleton)
      : model_(std::move(model)), template_(std::move(templ)), state_(*model_), writer_(skeleton.parents),
        y_(model_->info().config.joints * 9) {}
  bool push(const float* positions_mm, const std::uint8_t* observed, PoseFrame& out) noexcept override {
    network::solve_next_frame(*model_, state_, positions_mm, observed, y_.data());
    writer_.write(y_.data(), observed_fraction(observed, model_->info().config.markers), out);
    return true;
  }
  void reset() noexcept override { state_.reset(); }
  bool use_actor(const fit::Actor& actor) override {
    const auto& info = model_->info();
    if (!info.config.actor) return false;
    if (!template_) throw BadInputError("this actor model's markers are not the shipped layout's, so it cannot place an actor's");
    const fit::KinematicBody body = fit::body_for(actor, info.joints, info.parents, info.markers, *template_, fit::actor_label(actor));
    network::set_stream_actor(*model_, state_, fit::actor_offsets(body));
    return true;
  }

 private:
  std::shared_ptr<const network::StreamingModel> model_;
  std::shared_ptr<const fit::KinematicBody> template_;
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
        template_(actor_template(model_->info())),
        scratch_(model_, template_, skeleton_) {}
  const SolverInfo& info() const override { return info_; }
  const std::vector<std::string>& marker_slots() const override { return model_->info().markers; }
  int window_frames() const override { return model_->info().config.frames; }
  const SkeletonDefinition& skeleton() const override { return skeleton_; }
  std::unique_ptr<SolverStream> open_stream() const override {
    return std::make_unique<NetworkStream>(model_, template_, skeleton_);
  }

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
  std::shared_ptr<const fit::KinematicBody> template_;
  NetworkStream scratch_;
};

}  // namespace

std::unique_ptr<PoseSolver> make_network_solver(const std::string& model_path, int threads) {
  if (network::StreamingModel::is_causal_model(model_path))
    return std::make_unique<StreamingNetworkSolver>(network::StreamingModel::load(model_path), model_path);
  return load_window_solver(model_path, threads);  // LibTorch, in its own module
}

std::unique_ptr<PoseSolver> make_actor_network_solver(const std::string& model_path) {
  if (!network::StreamingModel::is_causal_model(model_path))
    throw BadInputError(model_path + ": not a causal model, which the usolver-actor solver runs (usolver-train --causal --actor)");
  network::StreamingModel model = network::StreamingModel::load(model_path);
  if (!model.info().config.actor)
    throw BadInputError(model_path + ": not conditioned on the actor (usolver-train --actor), which the usolver-actor solver runs");
  return std::make_unique<StreamingNetworkSolver>(std::move(model), model_path);
}

std::string default_model_path() { return network::shipped_model(network::kWindowModel); }
std::string default_streaming_model_path() { return network::shipped_model(network::kStreamingModel); }
std::string default_actor_model_path() { return network::shipped_model(network::kActorModel); }

}  // namespace usolver
