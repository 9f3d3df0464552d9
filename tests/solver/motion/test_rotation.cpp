#include <gtest/gtest.h>

#include "usolver/motion/rotation.hpp"
#include "usolver/motion/rng.hpp"

using namespace usolver::motion;

namespace {

Mat3 random_rotation(Rng& rng) {
  return axis_angle_to_matrix(Vec3(rng.normal(), rng.normal(), rng.normal()).normalized() * rng.uniform(0, M_PI));
}

}  // namespace

TEST(Rotation, EulerOrderComposesLeftToRight) {
  // 90 degrees about Z takes +X to +Y.
  EXPECT_TRUE((euler_to_matrix("ZXY", Vec3(M_PI / 2, 0, 0)) * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  const Vec3 a(0.3, -0.7, 1.1);
  const Mat3 expected = Eigen::AngleAxisd(a[0], Vec3::UnitZ()) * Eigen::AngleAxisd(a[1], Vec3::UnitX()) *
                        Eigen::AngleAxisd(a[2], Vec3::UnitY()).toRotationMatrix();
  EXPECT_TRUE(euler_to_matrix("ZXY", a).isApprox(expected, 1e-12));
  EXPECT_THROW(euler_to_matrix("XY", a), std::invalid_argument);
  EXPECT_THROW(euler_to_matrix("XYW", a), std::invalid_argument);
}

TEST(Rotation, QuaternionAndAxisAngleRoundTrip) {
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const Mat3 R = random_rotation(rng);
    const Quat q = matrix_to_quaternion(R);
    EXPECT_GE(q.w(), 0.0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_TRUE(quaternion_to_matrix(q).isApprox(R, 1e-10));
    EXPECT_TRUE(axis_angle_to_matrix(matrix_to_axis_angle(R)).isApprox(R, 1e-9));
  }
  EXPECT_TRUE(axis_angle_to_matrix(Vec3::Zero()).isApprox(Mat3::Identity()));
  EXPECT_NEAR(matrix_to_axis_angle(axis_angle_to_matrix(Vec3(0, 0, M_PI))).norm(), M_PI, 1e-9);
  // w = cos(theta / 2): a quarter turn about X.
  const Quat q = matrix_to_quaternion(axis_angle_to_matrix(Vec3(M_PI / 2, 0, 0)));
  EXPECT_NEAR(q.w(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q.x(), std::sqrt(0.5), 1e-12);
}

TEST(Rotation, SixDRoundTripsAndGramSchmidtRepairs) {
  Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    const Mat3 R = random_rotation(rng);
    const Rot6 r = matrix_to_6d(R);
    EXPECT_TRUE(r.head<3>().isApprox(R.col(0)));
    EXPECT_TRUE(sixd_to_matrix(r).isApprox(R, 1e-10));
  }
  // Not orthonormal in: a rotation out, first column's direction kept.
  Rot6 r;
  r << 2, 0, 0, 1, 3, 0;
  const Mat3 R = sixd_to_matrix(r);
  EXPECT_TRUE((R.transpose() * R).isApprox(Mat3::Identity(), 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(R.col(0).isApprox(Vec3::UnitX()));
  EXPECT_TRUE(R.col(1).isApprox(Vec3::UnitY()));
}

TEST(Rotation, GeodesicAngleOfKnownTurns) {
  const Mat3 A = axis_angle_to_matrix(Vec3(0.2, 0.1, -0.4));
  EXPECT_NEAR(geodesic_angle(A, A), 0.0, 1e-6);
  for (double angle : {0.1, 1.0, M_PI / 2, 3.0})
    EXPECT_NEAR(geodesic_angle(A, A * axis_angle_to_matrix(Vec3(0, angle, 0))), angle, 1e-7);
}
