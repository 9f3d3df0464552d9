#include "usolver/motion/rotation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace usolver::motion {

Mat3 euler_to_matrix(std::string_view order, const Vec3& angles_rad) {
  if (order.size() != 3) throw std::invalid_argument("expected a 3-axis Euler order, got '" + std::string(order) + "'");
  Mat3 R = Mat3::Identity();
  for (int i = 0; i < 3; ++i) {
    Vec3 axis;
    switch (order[i]) {
      case 'X': case 'x': axis = Vec3::UnitX(); break;
      case 'Y': case 'y': axis = Vec3::UnitY(); break;
      case 'Z': case 'z': axis = Vec3::UnitZ(); break;
      default: throw std::invalid_argument("expected Euler axes X, Y or Z, got '" + std::string(order) + "'");
    }
    R = R * Eigen::AngleAxisd(angles_rad[i], axis).toRotationMatrix();
  }
  return R;
}

Quat matrix_to_quaternion(const Mat3& R) {
  Quat q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

Mat3 quaternion_to_matrix(const Quat& q) { return q.normalized().toRotationMatrix(); }

Vec3 matrix_to_axis_angle(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Mat3 axis_angle_to_matrix(const Vec3& axis_angle) {
  const double angle = axis_angle.norm();
  if (angle < 1e-12) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, axis_angle / angle).toRotationMatrix();
}

Rot6 matrix_to_6d(const Mat3& R) {
  Rot6 r;
  r << R.col(0), R.col(1);
  return r;
}

Mat3 sixd_to_matrix(const Rot6& r) {
  const Vec3 a1 = r.head<3>(), a2 = r.tail<3>();
  const Vec3 b1 = a1.normalized();
  const Vec3 b2 = (a2 - b1.dot(a2) * b1).normalized();
  Mat3 R;
  R << b1, b2, b1.cross(b2);
  return R;
}

double geodesic_angle(const Mat3& A, const Mat3& B) {
  // |A - B|_F = 2 sqrt(2) sin(theta / 2) is well conditioned for small angles, where arccos of
  // the trace loses half the digits (float inputs would floor it at ~0.03 degrees).
  const double d = (A - B).norm() / (2.0 * std::sqrt(2.0));
  if (d < 0.7) return 2.0 * std::asin(d);
  const double c = ((A.transpose() * B).trace() - 1.0) / 2.0;
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace usolver::motion
