#include "usolver/motion/metrics.hpp"

#include <cmath>

#include "usolver/motion/joint_values.hpp"

namespace usolver::motion {
namespace {

const float* joint(const float* y, int t, int joints, int j) {
  return y + (static_cast<std::size_t>(t) * joints + j) * kJointValues;
}
Vec3 position(const float* y, int t, int joints, int j) { return joint_position_mm(joint(y, t, joints, j)); }
Mat3 rotation(const float* y, int t, int joints, int j) { return joint_rotation(joint(y, t, joints, j)); }

template <typename F>
double mean_over(int frames, int joints, F f) {
  if (frames <= 0 || joints <= 0) return 0;
  double sum = 0;
  for (int t = 0; t < frames; ++t)
    for (int j = 0; j < joints; ++j) sum += f(t, j);
  return sum / (static_cast<double>(frames) * joints);
}

}  // namespace

double mpjpe_mm(const float* yp, const float* yt, int frames, int joints) {
  return mean_over(frames, joints, [&](int t, int j) { return (position(yp, t, joints, j) - position(yt, t, joints, j)).norm(); });
}

double mpjre_deg(const float* yp, const float* yt, int frames, int joints) {
  return mean_over(frames, joints, [&](int t, int j) {
    return geodesic_angle(rotation(yt, t, joints, j), rotation(yp, t, joints, j)) * 180.0 / M_PI;
  });
}

double mpmpe_mm(const float* yp, const float* yt, int frames, int joints, const BoundLayout& layout,
                const float* offsets_mm) {
  return mean_over(frames, layout.size(), [&](int t, int m) {
    const int j = layout.joint[m];
    const Vec3 o(offsets_mm[m * 3], offsets_mm[m * 3 + 1], offsets_mm[m * 3 + 2]);
    const Vec3 a = position(yp, t, joints, j) + rotation(yp, t, joints, j) * o;
    const Vec3 b = position(yt, t, joints, j) + rotation(yt, t, joints, j) * o;
    return (a - b).norm();
  });
}

double acceleration_error_mm(const float* yp, const float* yt, int frames, int joints) {
  if (frames < 3) return 0;
  return mean_over(frames - 2, joints, [&](int t, int j) {
    auto accel = [&](const float* y) -> Vec3 {
      return position(y, t + 2, joints, j) - 2 * position(y, t + 1, joints, j) + position(y, t, joints, j);
    };
    return (accel(yp) - accel(yt)).norm();
  });
}

}  // namespace usolver::motion
