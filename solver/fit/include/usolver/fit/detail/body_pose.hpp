#pragma once
// Internal to the kinematic fit: one frame's pose of a KinematicBody, its forward kinematics and
// the update both the per-frame fit and the calibration's bundle adjustment step with.
#include <vector>

#include "usolver/fit/kinematic_body.hpp"

namespace usolver::fit::detail {

/// A pose increment is 3 + 3J numbers: the root's translation (mm), then per joint a world
/// rotation vector (rad) that turns the joint's whole subtree about the joint.
inline int pose_parameters(int joints) { return 3 + 3 * joints; }

inline Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

struct BodyPose {
  Vec3 root = Vec3::Zero();  ///< p_W_root, mm
  std::vector<Mat3> local;   ///< per joint: R_parent^T R_WJ (root: R_W_root)
  std::vector<Mat3> R;       ///< R_WJ, from forward()
  std::vector<Vec3> p;       ///< p_WJ, mm, from forward()

  explicit BodyPose(int joints = 0) : local(joints, Mat3::Identity()), R(local), p(joints, Vec3::Zero()) {}
  void forward(const KinematicBody& body);
  /// Applies an increment (pose_parameters numbers) and re-runs forward().
  void apply(const KinematicBody& body, const double* delta);
  /// Where marker m is in this pose, mm world.
  Vec3 marker(const KinematicBody& body, int m) const {
    const int j = body.marker_joint[m];
    return p[j] + R[j] * body.marker_mm[m];
  }
};

/// Per joint: itself, then its ancestors up to the root.
std::vector<std::vector<int>> ancestor_chains(const std::vector<int>& parents);

/// The Geman-McClure IRLS weight of a squared residual at robust scale c.
inline double robust_weight(double r2, double c) {
  const double s = 1.0 + r2 / (c * c);
  return 1.0 / (s * s);
}
inline double robust_cost(double r2, double c) { return c * c * r2 / (c * c + r2); }

}  // namespace usolver::fit::detail
