#include "usolver/network/take_solvers.hpp"

#include "model_metadata.hpp"
#include "usolver/fit/kinematic_fit.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/transport/errors.hpp"

namespace usolver::network {

namespace {

class NetworkTakeSolver final : public TakeSolver {
 public:
  NetworkTakeSolver(const std::string& path, int batch, int threads)
      : model_(UsolverModel::load(path)), batch_(batch), threads_(threads) {}
  const ModelInfo& info() const override { return model_.info(); }
  std::vector<float> solve(const motion::MarkerTrajectories& slotted, Protocol protocol, double) override {
    return solve_take(model_, slotted, protocol, batch_, threads_);
  }
  bool causal() const override { return model_.info().config.causal; }
  std::int64_t parameter_count() const override { return model_.parameter_count(); }

 private:
  UsolverModel model_;
  int batch_, threads_;
};

class KinematicTakeSolver final : public TakeSolver {
 public:
  explicit KinematicTakeSolver(const std::string& model_path)
      : info_(read_model_info(model_path, read_safetensors(model_path))) {
    const motion::MarkerLayout layout = motion::load_marker_layout(motion::default_marker_layout_path());
    if (layout.names() != info_.markers)
      throw BadInputError(model_path + ": its marker slots are not the shipped layout's (" + layout.name + "), which ik needs");
    body_ = fit::template_body(info_.joints, info_.parents, info_.rest_offsets_mm, layout);
  }
  const ModelInfo& info() const override { return info_; }
  std::vector<float> solve(const motion::MarkerTrajectories& slotted, Protocol, double rate_hz) override {
    return fit::fit_take(body_, slotted.positions_mm.data(), slotted.valid.data(), slotted.frame_count, rate_hz);
  }
  bool causal() const override { return true; }
  std::int64_t parameter_count() const override { return 0; }

 private:
  ModelInfo info_;
  fit::KinematicBody body_;
};

}  // namespace

const std::vector<std::pair<std::string, std::string>>& take_solver_names() {
  static const std::vector<std::pair<std::string, std::string>> names{
      {"usolver", "U-Solver, the network in --model (the default)"},
      {"ik", "kinematic fit: per-frame robust Levenberg-Marquardt on --model's skeleton and the shipped layout, "
             "bones and marker offsets calibrated on each take's first 2 s"},
  };
  return names;
}

std::unique_ptr<TakeSolver> make_take_solver(const std::string& name, const std::string& model_path, int batch, int threads) {
  if (name == "usolver") return std::make_unique<NetworkTakeSolver>(model_path, batch, threads);
  if (name == "ik") return std::make_unique<KinematicTakeSolver>(model_path);
  std::string known;
  for (const auto& [n, _] : take_solver_names()) known += (known.empty() ? "" : ", ") + n;
  throw BadInputError("no solver named '" + name + "' (known: " + known + ")");
}

}  // namespace usolver::network
