#include "usolver/solver/network_solver.hpp"

#include <algorithm>
#include <cstring>

#include "usolver/motion/joint_values.hpp"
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

class NetworkSolver final : public PoseSolver {
 public:
  NetworkSolver(network::UsolverModel model, const std::string& path) : model_(std::move(model)) {
    const auto& i = model_.info();
    info_ = {"usolver", path,
             "U-Solver network (d_model " + std::to_string(i.config.d_model) + ", T " + std::to_string(i.config.frames) +
                 ", L " + std::to_string(i.config.stages) + ")"};
    skeleton_.solver = "usolver";
    skeleton_.joint_names = i.joints;
    for (int j = 0; j < i.config.joints; ++j) {
      skeleton_.parents.push_back(static_cast<std::int16_t>(i.parents[j]));
      skeleton_.rest_offsets.push_back({i.rest_offsets_mm[j * 3], i.rest_offsets_mm[j * 3 + 1], i.rest_offsets_mm[j * 3 + 2]});
    }
    y_.resize(static_cast<std::size_t>(i.config.frames) * i.config.joints * 9);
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
    int observed_now = 0;
    for (int m = 0; m < w.markers; ++m) observed_now += w.is_observed(target, m);
    out.joints.resize(J);
    out.confidence.assign(J, static_cast<float>(observed_now) / static_cast<float>(w.markers));
    out.quality = out.confidence.empty() ? 0.f : out.confidence[0];
    R_.resize(J);
    p_.resize(J);
    for (int j = 0; j < J; ++j) {
      const float* v = &y_[(static_cast<std::size_t>(target) * J + j) * motion::kJointValues];
      R_[j] = motion::joint_rotation(v);
      p_[j] = motion::joint_position_mm(v);
      const int parent = skeleton_.parents[j];
      const Mat3 local = parent < 0 ? R_[j] : Mat3(R_[parent].transpose() * R_[j]);
      const Vec3 t = parent < 0 ? p_[j] : Vec3(R_[parent].transpose() * (p_[j] - p_[parent]));
      out.joints[j] = {to_quat(local), to_vec(t), to_quat(R_[j]), to_vec(p_[j])};
    }
    return true;
  }

 private:
  network::UsolverModel model_;
  SolverInfo info_;
  SkeletonDefinition skeleton_;
  std::vector<float> y_;
  std::vector<Mat3> R_;
  std::vector<Vec3> p_;
};

}  // namespace

std::unique_ptr<PoseSolver> make_network_solver(const std::string& model_path, int threads) {
  network::configure_torch(threads);
  return std::make_unique<NetworkSolver>(network::UsolverModel::load(model_path), model_path);
}

std::string default_model_path() { return USOLVER_DEFAULT_MODEL; }

}  // namespace usolver
