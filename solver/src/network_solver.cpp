#include "usolver/solver/network_solver.hpp"

#include <algorithm>
#include <cstring>

#include "usolver/motion/joint_values.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/network/usolver_model.hpp"

namespace usolver {
namespace {

using motion::Mat3;
using motion::Vec3;

Quatf to_quat(const Mat3& R) {
  const auto q = motion::matrix_to_quaternion(R);
  return {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
}
Vec3f to_vec(const Vec3& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())}; }

// One frame's network output (J * 9: 6D of R_WJ, p_WJ in mm) -> a PoseFrame's joints, global
// from the network and local derived from them along the skeleton's parents.
class PoseWriter {
 public:
  explicit PoseWriter(std::vector<std::int16_t> parents)
      : parents_(std::move(parents)), R_(parents_.size()), p_(parents_.size()) {}
  /// observed_fraction: the share of the frame's markers that were measured (0..1).
  void write(const float* y, float observed_fraction, PoseFrame& out) {
    const int J = static_cast<int>(parents_.size());
    out.joints.resize(J);
    out.confidence.assign(J, observed_fraction);
    out.quality = observed_fraction;
    for (int j = 0; j < J; ++j) {
      const float* v = y + static_cast<std::size_t>(j) * motion::kJointValues;
      R_[j] = motion::joint_rotation(v);
      p_[j] = motion::joint_position_mm(v);
      const int parent = parents_[j];
      const Mat3 local = parent < 0 ? R_[j] : Mat3(R_[parent].transpose() * R_[j]);
      const Vec3 t = parent < 0 ? p_[j] : Vec3(R_[parent].transpose() * (p_[j] - p_[parent]));
      out.joints[j] = {to_quat(local), to_vec(t), to_quat(R_[j]), to_vec(p_[j])};
    }
  }

 private:
  std::vector<std::int16_t> parents_;
  std::vector<Mat3> R_;
  std::vector<Vec3> p_;
};

float observed_fraction(const std::uint8_t* observed, int markers) {
  int n = 0;
  for (int m = 0; m < markers; ++m) n += observed[m] != 0;
  return markers ? static_cast<float>(n) / static_cast<float>(markers) : 0.f;
}

SkeletonDefinition skeleton_of(const network::ModelInfo& i) {
  SkeletonDefinition s;
  s.solver = "usolver";
  s.joint_names = i.joints;
  for (int j = 0; j < i.config.joints; ++j) {
    s.parents.push_back(static_cast<std::int16_t>(i.parents[j]));
    s.rest_offsets.push_back({i.rest_offsets_mm[j * 3], i.rest_offsets_mm[j * 3 + 1], i.rest_offsets_mm[j * 3 + 2]});
  }
  return s;
}

std::string describe(const network::NetworkConfig& c) {
  return c.causal ? "streaming U-Solver network (causal; d_model " + std::to_string(c.d_model) + ", lookback " +
                        std::to_string(c.lookback) + " frames, L " + std::to_string(c.stages) + ")"
                  : "U-Solver network (d_model " + std::to_string(c.d_model) + ", T " + std::to_string(c.frames) + ", L " +
                        std::to_string(c.stages) + ")";
}

class NetworkSolver final : public PoseSolver {
 public:
  NetworkSolver(network::UsolverModel model, const std::string& path)
      : model_(std::move(model)),
        info_{"usolver", path, describe(model_.info().config)},
        skeleton_(skeleton_of(model_.info())),
        writer_(skeleton_.parents) {
    y_.resize(static_cast<std::size_t>(model_.frames()) * model_.info().config.joints * 9);
  }
  const SolverInfo& info() const override { return info_; }
  const std::vector<std::string>& marker_slots() const override { return model_.info().markers; }
  int window_frames() const override { return model_.frames(); }
  const SkeletonDefinition& skeleton() const override { return skeleton_; }

  bool solve(const MarkerWindow& w, int target, PoseFrame& out) noexcept override {
    const int J = model_.info().config.joints, T = model_.frames();
    if (w.frames != T || w.markers != static_cast<int>(marker_slots().size()) || target < 0 || target >= T) return false;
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
};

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
        info_{"usolver", path, describe(model_->info().config)},
        skeleton_(skeleton_of(model_->info())),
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
  network::configure_torch(threads);
  return std::make_unique<NetworkSolver>(network::UsolverModel::load(model_path), model_path);
}

std::string default_model_path() { return USOLVER_DEFAULT_MODEL; }
std::string default_streaming_model_path() { return USOLVER_STREAMING_MODEL; }

}  // namespace usolver
