#pragma once
// One joint's nine values in the window Y layout: the 6D of R_WJ (r00 r10 r20 r01 r11 r21), then
// p_WJ in mm. The generator writes it, the network predicts it, metrics and tools read it.
#include "usolver/motion/rotation.hpp"

namespace usolver::motion {

inline constexpr int kJointValues = 9;

inline void write_joint_values(const Mat3& R_WJ, const Vec3& p_WJ_mm, float* y) {
  for (int k = 0; k < 3; ++k) {
    y[k] = static_cast<float>(R_WJ(k, 0));
    y[3 + k] = static_cast<float>(R_WJ(k, 1));
    y[6 + k] = static_cast<float>(p_WJ_mm[k]);
  }
}

/// R_WJ, orthonormalised (Gram-Schmidt), so predicted values need not be exact rotations.
inline Mat3 joint_rotation(const float* y) {
  Rot6 r;
  for (int k = 0; k < 6; ++k) r[k] = y[k];
  return sixd_to_matrix(r);
}

inline Vec3 joint_position_mm(const float* y) { return {y[6], y[7], y[8]}; }

}  // namespace usolver::motion
