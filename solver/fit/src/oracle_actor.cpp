#include "usolver/fit/oracle_actor.hpp"

#include <cmath>

#include "usolver/motion/layout_calibration.hpp"
#include "usolver/motion/motion_library.hpp"

namespace usolver::fit {

Actor oracle_actor(const motion::Take& solve, const motion::SkeletonProfile& bound_profile, const motion::MarkerTrajectories& capture,
                   int marker_shift, const motion::MarkerLayout& layout, int* samples) {
  const motion::LayoutCalibration cal = motion::calibrate_layout(layout, bound_profile, solve, capture, marker_shift);
  const motion::ProfileTake bones = motion::to_profile_take(solve, bound_profile);
  Actor a;
  a.skeleton = bound_profile.name;
  a.layout = cal.layout.name;
  a.joints = bound_profile.joints;
  a.markers = cal.layout.names();
  a.body = template_body(bound_profile.joints, bound_profile.parents, flattened(bones.offsets_mm), cal.layout);
  double sq = 0;
  int seen = 0;
  for (const auto& f : cal.fits) {
    a.residual_mm.push_back(f.rms_mm);
    sq += f.rms_mm * f.rms_mm * f.frames;
    seen += f.frames;
  }
  a.poorly_constrained.assign(a.markers.size(), false);
  a.bone_poorly_constrained.assign(a.joints.size(), false);
  a.rms_mm = seen ? std::sqrt(sq / seen) : 0;
  if (samples) *samples = seen;
  return a;
}

RestPose centred_rest_pose(const KinematicBody& body) {
  RestPose r;
  for (int j = 0; j < body.joints(); ++j) r.joints.push_back((body.parents[j] < 0 ? Vec3::Zero() : r.joints[body.parents[j]]) + body.bone_mm[j]);
  Vec3 centroid = Vec3::Zero();
  for (int m = 0; m < body.markers(); ++m) {
    r.markers.push_back(r.joints[body.marker_joint[m]] + body.marker_mm[m]);
    centroid += r.markers.back();
  }
  if (body.markers() > 0) centroid /= body.markers();
  for (auto& p : r.joints) p -= centroid;
  for (auto& p : r.markers) p -= centroid;
  return r;
}

}  // namespace usolver::fit
