#pragma once
// Rotation conversions. Every function maps between representations of the same rotation R
// (a proper orthonormal 3x3 matrix acting on column vectors); angles are in radians.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string_view>

namespace usolver::motion {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
/// The 6D representation of Zhou et al. 2019: the first two columns of R, stacked
/// (r00 r10 r20 r01 r11 r21).
using Rot6 = Eigen::Matrix<double, 6, 1>;

/// R = R_a(angles[0]) * R_b(angles[1]) * R_c(angles[2]) for order "abc" (e.g. "ZXY" as in a
/// BVH channel list, "ZYX" for ASF's "XYZ" axis spec, which applies X first). Throws
/// std::invalid_argument for an order that is not three letters of X, Y, Z.
Mat3 euler_to_matrix(std::string_view order, const Vec3& angles_rad);

Quat matrix_to_quaternion(const Mat3& R);  ///< unit quaternion with w >= 0
Mat3 quaternion_to_matrix(const Quat& q);  ///< q need not be normalised

/// Rotation vector (axis * angle, angle in [0, pi]) and back.
Vec3 matrix_to_axis_angle(const Mat3& R);
Mat3 axis_angle_to_matrix(const Vec3& axis_angle);

Rot6 matrix_to_6d(const Mat3& R);
/// Gram-Schmidt on the two stored columns: any 6 numbers whose columns are not parallel give a
/// rotation; the first column keeps its direction.
Mat3 sixd_to_matrix(const Rot6& r);

/// The geodesic distance arccos((tr(A^T B) - 1) / 2), in radians, computed stably for small angles.
double geodesic_angle(const Mat3& A, const Mat3& B);

}  // namespace usolver::motion
