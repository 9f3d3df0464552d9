#pragma once
// How a motion file's axes and units map into the world frame (the C3D frame of the capture).
#include "usolver/motion/rotation.hpp"

namespace usolver::motion {

struct WorldFrame {
  Mat3 A = Mat3::Identity();  ///< p_W = A * p_file * mm_per_unit; A is a proper rotation
  double mm_per_unit = 1.0;
};

/// CMU / HDM05 ASF-AMC (Y up, :units length L => 1 unit = 25.4 / L mm) into the C3D frame of CMU
/// captures (Z up, mm): c3d (X, Y, Z) = amc (z, x, y) * 25.4 / L. Checked on real/cmu-01_01.
WorldFrame asf_to_c3d(double asf_length_unit);

}  // namespace usolver::motion
