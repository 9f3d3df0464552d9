#pragma once
// A seven-joint body with four markers per joint and a smooth synthetic motion for it, so the
// kinematic fit's tests know the exact answer.
#include <cmath>
#include <cstdint>
#include <vector>

#include "usolver/fit/kinematic_body.hpp"
#include "usolver/motion/skeleton.hpp"

namespace toy {

using usolver::motion::Mat3;
using usolver::motion::Quat;
using usolver::motion::Vec3;

inline usolver::fit::KinematicBody body() {
  usolver::fit::KinematicBody b;
  b.parents = {-1, 0, 1, 0, 3, 2, 5};  // root, spine, chest, hip, knee, shoulder, elbow
  b.bone_mm = {Vec3::Zero(), {0, 0, 150}, {0, 0, 250}, {0, 100, -80}, {0, 0, -420}, {0, 180, 200}, {0, 280, 0}};
  for (int j = 0; j < 7; ++j)
    for (const Vec3& o : {Vec3(60, 0, 0), Vec3(-40, 50, 20), Vec3(0, -45, 70), Vec3(30, -60, -40)}) {
      b.marker_joint.push_back(j);
      b.marker_mm.push_back(o + Vec3(5.0 * j, 0, 0));
      b.marker_sigma_mm.push_back(Vec3::Constant(20));
    }
  return b;
}

/// Frame t of a motion: every joint swinging about two axes, the root walking and turning.
struct Pose {
  std::vector<Mat3> R_WJ;
  std::vector<Vec3> p_WJ;
};
inline Pose pose(const usolver::fit::KinematicBody& b, int t) {
  usolver::motion::Skeleton s;
  s.parents = b.parents;
  s.offsets_mm = b.bone_mm;
  s.names.resize(b.parents.size());
  std::vector<Quat> local;
  for (int j = 0; j < b.joints(); ++j) {
    // Two axes at different rates: a joint turning about one axis only would leave its centre
    // unknown along that axis (a hinge), for any calibration.
    const Vec3 axis = Vec3(std::sin(j + 1.0), std::cos(2.0 * j), 0.5).normalized();
    const Vec3 other = axis.unitOrthogonal();
    const double angle = j == 0 ? 0.3 + 0.004 * t : 0.7 * std::sin(0.03 * t + j);
    local.emplace_back(Eigen::AngleAxisd(angle, axis) * Eigen::AngleAxisd(0.5 * std::sin(0.071 * t + 2.0 * j), other));
  }
  usolver::motion::GlobalPose g;
  usolver::motion::forward_kinematics(s, Vec3(1000 + 5.0 * t, -500 + 2.0 * t, 950), local.data(), g);
  return {g.R_WJ, g.p_WJ};
}

/// The markers of a pose (markers * 3 floats, mm), all observed.
inline std::vector<float> markers(const usolver::fit::KinematicBody& b, const Pose& p) {
  std::vector<float> x;
  for (int m = 0; m < b.markers(); ++m) {
    const int j = b.marker_joint[m];
    const Vec3 q = p.p_WJ[j] + p.R_WJ[j] * b.marker_mm[m];
    for (int k = 0; k < 3; ++k) x.push_back(static_cast<float>(q[k]));
  }
  return x;
}

/// An actor unlike `templ`: every bone 8 % longer, every marker moved by up to 25 mm.
inline usolver::fit::KinematicBody unlike(const usolver::fit::KinematicBody& templ) {
  usolver::fit::KinematicBody a = templ;
  for (int j = 1; j < a.joints(); ++j) a.bone_mm[j] *= 1.08;
  for (int m = 0; m < a.markers(); ++m) a.marker_mm[m] += Vec3(std::sin(1.7 * m), std::cos(2.3 * m), std::sin(0.9 * m + 1)) * 14.0;
  return a;
}

/// A take of a body's motion: markers * 3 floats a frame (mm), every marker observed, and the poses.
struct Take {
  std::vector<float> xyz;
  std::vector<std::uint8_t> seen;
  int frames = 0;
  std::vector<Pose> poses;
};

/// `frames` frames of the body's markers; `motion` scales the pose's time (0: one pose held).
inline Take take_of(const usolver::fit::KinematicBody& b, int frames, double motion) {
  Take t;
  t.frames = frames;
  for (int f = 0; f < frames; ++f) {
    t.poses.push_back(pose(b, static_cast<int>(f * motion)));
    const auto x = markers(b, t.poses.back());
    t.xyz.insert(t.xyz.end(), x.begin(), x.end());
  }
  t.seen.assign(static_cast<std::size_t>(frames) * b.markers(), 1);
  return t;
}

}  // namespace toy
