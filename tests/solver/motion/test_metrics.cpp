#include <gtest/gtest.h>

#include "usolver/motion/metrics.hpp"

using namespace usolver::motion;

namespace {

// A sequence of `frames` x `joints` in the Y layout with identity rotations.
std::vector<float> still(int frames, int joints) {
  std::vector<float> y(static_cast<std::size_t>(frames) * joints * 9, 0.f);
  for (int i = 0; i < frames * joints; ++i) {
    y[i * 9 + 0] = 1;  // first column (1, 0, 0)
    y[i * 9 + 4] = 1;  // second column (0, 1, 0)
    y[i * 9 + 6] = static_cast<float>(i * 10);
  }
  return y;
}

void set_rotation(std::vector<float>& y, int i, const Mat3& R) {
  const Rot6 r = matrix_to_6d(R);
  for (int k = 0; k < 6; ++k) y[i * 9 + k] = static_cast<float>(r[k]);
}

}  // namespace

TEST(Metrics, KnownAnswers) {
  const int T = 5, J = 2;
  const auto truth = still(T, J);
  EXPECT_DOUBLE_EQ(mpjpe_mm(truth.data(), truth.data(), T, J), 0.0);
  // Every joint off by (3, 4, 0) mm: MPJPE 5 mm; a constant offset has no acceleration error.
  auto moved = truth;
  for (int i = 0; i < T * J; ++i) moved[i * 9 + 6] += 3, moved[i * 9 + 7] += 4;
  EXPECT_NEAR(mpjpe_mm(moved.data(), truth.data(), T, J), 5.0, 1e-5);
  EXPECT_NEAR(acceleration_error_mm(moved.data(), truth.data(), T, J), 0.0, 1e-5);
  // One frame of one joint 6 mm off: a = (0, 6, -12, 6, 0) around it, over 3 interior frames.
  auto spike = truth;
  spike[(2 * J + 0) * 9 + 8] += 6;
  EXPECT_NEAR(mpjpe_mm(spike.data(), truth.data(), T, J), 6.0 / (T * J), 1e-5);
  EXPECT_NEAR(acceleration_error_mm(spike.data(), truth.data(), T, J), (6.0 + 12.0 + 6.0) / (3 * J), 1e-5);
  // Every joint turned 30 degrees: MPJRE 30. A marker 100 mm out along X moves by the chord.
  auto turned = truth;
  for (int i = 0; i < T * J; ++i) set_rotation(turned, i, axis_angle_to_matrix(Vec3(0, 0, M_PI / 6)));
  EXPECT_NEAR(mpjre_deg(turned.data(), truth.data(), T, J), 30.0, 1e-3);
  EXPECT_NEAR(mpjpe_mm(turned.data(), truth.data(), T, J), 0.0, 1e-6);
  BoundLayout layout{{1}, {Vec3(100, 0, 0)}};
  const float offsets[3] = {100, 0, 0};
  EXPECT_NEAR(mpmpe_mm(turned.data(), truth.data(), T, J, layout, offsets), 2 * 100 * std::sin(M_PI / 12), 1e-3);
  // Predicted 6D need not be orthonormal: it is repaired before scoring.
  auto scaled = truth;
  for (int i = 0; i < T * J; ++i) scaled[i * 9 + 0] = 3, scaled[i * 9 + 3] = 0.5f;
  EXPECT_NEAR(mpjre_deg(scaled.data(), truth.data(), T, J), 0.0, 1e-3);
  EXPECT_EQ(acceleration_error_mm(truth.data(), truth.data(), 2, J), 0.0);
}
