#pragma once
// Plain value types for positions and rotations on the wire; no maths, no Eigen.

namespace usolver {

/// A position or offset in millimetres; the frame is named by the variable holding it.
struct Vec3f {
  float x = 0.f, y = 0.f, z = 0.f;
};

/// A unit quaternion, component order (w, x, y, z), Hamilton convention.
struct Quatf {
  float w = 1.f, x = 0.f, y = 0.f, z = 0.f;
};

}  // namespace usolver
