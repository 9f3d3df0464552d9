#include "usolver/solver/cluster_solver.hpp"

#include <Eigen/Geometry>

namespace usolver {
namespace {

using Vec3 = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3f;

class ClusterSolver final : public PoseSolver {
 public:
  ClusterSolver(MarkerProfile profile, int window_frames)
      : profile_(std::move(profile)), window_frames_(window_frames) {
    info_ = {"cluster", "profile " + profile_.name,
             "marker-cluster solver (joint centres from fixed marker blends; not U-Solver)"};
    profile_.skeleton.solver = info_.name;
    const auto m = profile_.markers.size();
    latest_.resize(m);
    fresh_.resize(m);
    const auto j = profile_.skeleton.joint_names.size();
    positions_.resize(j);
    rotations_.resize(j);
  }

  const SolverInfo& info() const override { return info_; }
  const std::vector<std::string>& marker_slots() const override { return profile_.markers; }
  int window_frames() const override { return window_frames_; }
  const SkeletonDefinition& skeleton() const override { return profile_.skeleton; }

  bool solve(const MarkerWindow& w, int target, PoseFrame& out) noexcept override {
    if (w.markers != static_cast<int>(latest_.size()) || target < 0 || target >= w.frames)
      return false;
    // Latest observation of each marker at or before the target frame.
    int observed_now = 0;
    for (int m = 0; m < w.markers; ++m) {
      latest_[m] = nullptr;
      fresh_[m] = w.is_observed(target, m);
      observed_now += fresh_[m];
      for (int f = target; f >= 0; --f)
        if (w.is_observed(f, m)) {
          latest_[m] = w.position(f, m);
          break;
        }
    }
    const auto n = profile_.cluster.size();
    out.joints.resize(n);
    out.confidence.resize(n);
    out.quality = static_cast<float>(observed_now) / static_cast<float>(w.markers);
    const auto& parents = profile_.skeleton.parents;
    for (std::size_t j = 0; j < n; ++j) {
      const auto& c = profile_.cluster[j];
      const int parent = parents[j];
      float fresh = 0;
      Vec3 p, aim, from, to;
      const bool placed = blend(c.position, p, &fresh);
      if (!placed) {
        if (parent < 0) return false;  // no root, no pose
        const auto& o = profile_.skeleton.rest_offsets[j];
        p = positions_[parent] + rotations_[parent] * Vec3(o.x, o.y, o.z);
        fresh = 0;
      }
      Mat3 r = parent < 0 ? Mat3::Identity() : rotations_[parent];
      if (blend(c.aim, aim) && blend(c.lateral_from, from) && blend(c.lateral_to, to)) {
        const Vec3 y = aim - p;
        const Vec3 lateral = to - from;
        if (y.norm() > 1e-3f) {
          const Vec3 yn = y.normalized();
          const Vec3 x = lateral - lateral.dot(yn) * yn;
          if (x.norm() > 1e-3f) {
            r.col(0) = x.normalized();
            r.col(1) = yn;
            r.col(2) = r.col(0).cross(yn);
          }
        }
      }
      positions_[j] = p;
      rotations_[j] = r;
      auto& jp = out.joints[j];
      jp.global_rotation = to_quat(r);
      jp.global_translation = {p.x(), p.y(), p.z()};
      if (parent < 0) {
        jp.local_rotation = jp.global_rotation;
        jp.local_translation = jp.global_translation;
      } else {
        const Mat3 rp_t = rotations_[parent].transpose();
        jp.local_rotation = to_quat(rp_t * r);
        const Vec3 t = rp_t * (p - positions_[parent]);
        jp.local_translation = {t.x(), t.y(), t.z()};
      }
      out.confidence[j] = fresh;
    }
    return true;
  }

 private:
  // Weighted blend of the markers' latest observations; false if under half the weight is known.
  bool blend(const MarkerBlend& b, Vec3& out, float* fresh_fraction = nullptr) const {
    Vec3 sum = Vec3::Zero();
    float known = 0, fresh = 0, total = 0;
    for (const auto& [slot, weight] : b) {
      total += std::abs(weight);
      if (!latest_[slot]) continue;
      sum += weight * Eigen::Map<const Vec3>(latest_[slot]);
      known += weight;
      if (fresh_[slot]) fresh += std::abs(weight);
    }
    if (known < 0.5f) return false;
    out = sum / known;
    if (fresh_fraction) *fresh_fraction = fresh / total;
    return true;
  }

  static Quatf to_quat(const Mat3& r) {
    Eigen::Quaternionf q(r);
    q.normalize();
    return {q.w(), q.x(), q.y(), q.z()};
  }

  MarkerProfile profile_;
  int window_frames_;
  SolverInfo info_;
  std::vector<const float*> latest_;
  std::vector<std::uint8_t> fresh_;
  std::vector<Vec3> positions_;
  std::vector<Mat3> rotations_;
};

}  // namespace

std::unique_ptr<PoseSolver> make_cluster_solver(MarkerProfile profile, int window_frames) {
  return std::make_unique<ClusterSolver>(std::move(profile), window_frames);
}

}  // namespace usolver
