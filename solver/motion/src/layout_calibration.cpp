#include "usolver/motion/layout_calibration.hpp"

#include <cctype>
#include <cmath>
#include <limits>

#include "usolver/core/errors.hpp"

namespace usolver::motion {

namespace {

struct Fit {
  Vec3 offset = Vec3::Zero();
  double rms = 0;
  int frames = 0;
};

// Closed form: R is orthonormal, so the best constant offset is the mean of R^T (x - p).
Fit fit_rigid(const std::vector<GlobalPose>& poses, int joint, const MarkerTrajectories& m, int marker, int shift) {
  Fit f;
  auto each = [&](auto&& body) {
    for (int t = 0; t < static_cast<int>(poses.size()); ++t) {
      const int k = t + shift;
      if (k < 0 || k >= m.frame_count) continue;
      const std::size_t i = static_cast<std::size_t>(k) * m.marker_count() + marker;
      if (!m.valid[i]) continue;
      const Vec3 x(m.positions_mm[i * 3], m.positions_mm[i * 3 + 1], m.positions_mm[i * 3 + 2]);
      body(poses[t].R_WJ[joint], poses[t].p_WJ[joint], x);
    }
  };
  each([&](const Mat3& R, const Vec3& p, const Vec3& x) { f.offset += R.transpose() * (x - p); ++f.frames; });
  if (f.frames == 0) return f;
  f.offset /= f.frames;
  double sq = 0;
  each([&](const Mat3& R, const Vec3& p, const Vec3& x) { sq += (R * f.offset + p - x).squaredNorm(); });
  f.rms = std::sqrt(sq / f.frames);
  return f;
}

}  // namespace

LayoutCalibration calibrate_layout(const MarkerLayout& templ, const SkeletonProfile& profile, const Take& solve,
                                   const MarkerTrajectories& markers, int marker_shift) {
  const int frames = solve.motion.frame_count();
  std::vector<GlobalPose> full(frames), poses(frames);
  for (int t = 0; t < frames; ++t) {
    forward_kinematics(solve.skeleton, solve.motion.root_mm[t], solve.motion.frame_local(t, solve.skeleton.size()), full[t]);
    for (int j = 0; j < profile.size(); ++j) {
      poses[t].R_WJ.push_back(full[t].R_WJ[profile.source[j]]);
      poses[t].p_WJ.push_back(full[t].p_WJ[profile.source[j]]);
    }
  }
  LayoutCalibration out;
  out.layout = templ;
  const BoundLayout bound = bind_layout(templ, profile.joints);
  for (std::size_t i = 0; i < out.layout.markers.size(); ++i) {
    MarkerPlacement& placement = out.layout.markers[i];
    const int m = markers.find(placement.name);
    if (m < 0) throw BadInputError("calibration: the capture has no marker " + placement.name);
    MarkerFit fit;
    fit.marker = placement.name;
    fit.joint = placement.joint;
    const Fit own = fit_rigid(poses, bound.joint[i], markers, m, marker_shift);
    if (own.frames < 10)
      throw BadInputError("calibration: marker " + placement.name + " is seen in " + std::to_string(own.frames) +
                          " paired frames; at least 10 are needed");
    fit.offset_mm = own.offset;
    fit.rms_mm = own.rms;
    fit.frames = own.frames;
    fit.best_rms_mm = std::numeric_limits<double>::infinity();
    for (int j = 0; j < profile.size(); ++j) {
      const Fit other = fit_rigid(poses, j, markers, m, marker_shift);
      if (other.rms < fit.best_rms_mm) {
        fit.best_rms_mm = other.rms;
        fit.best_joint = profile.joints[j];
      }
    }
    placement.offset_mm = own.offset;
    placement.residual_mm = std::round(own.rms * 100) / 100;
    out.fits.push_back(fit);
  }
  // Root against the waist centroid, where all four waist markers are seen.
  const char* waist[] = {"LFWT", "RFWT", "LBWT", "RBWT"};
  int w[4];
  for (int i = 0; i < 4; ++i) {
    w[i] = markers.find(waist[i]);
    if (w[i] < 0) throw BadInputError(std::string("calibration: the capture has no waist marker ") + waist[i]);
  }
  MarkerTrajectories centroid;
  centroid.labels = {"waist"};
  centroid.frame_count = markers.frame_count;
  for (int k = 0; k < markers.frame_count; ++k) {
    Vec3 c = Vec3::Zero();
    bool ok = true;
    for (int i : w) {
      const std::size_t at = static_cast<std::size_t>(k) * markers.marker_count() + i;
      ok = ok && markers.valid[at];
      c += Vec3(markers.positions_mm[at * 3], markers.positions_mm[at * 3 + 1], markers.positions_mm[at * 3 + 2]) / 4;
    }
    centroid.valid.push_back(ok);
    for (int a = 0; a < 3; ++a) centroid.positions_mm.push_back(static_cast<float>(c[a]));
  }
  const Fit root = fit_rigid(poses, 0, centroid, 0, marker_shift);
  out.root.frames = root.frames;
  out.root.offset_in_root_mm = root.offset;
  out.root.rigid_rms_mm = root.rms;
  double dist = 0;
  for (int t = 0; t < frames; ++t) {
    const int k = t + marker_shift;
    if (k < 0 || k >= markers.frame_count || !centroid.valid[k]) continue;
    dist += (Vec3(centroid.positions_mm[k * 3], centroid.positions_mm[k * 3 + 1], centroid.positions_mm[k * 3 + 2]) -
             poses[t].p_WJ[0]).norm();
  }
  out.root.mean_distance_mm = root.frames ? dist / root.frames : 0;
  for (int s = -3; s <= 3; ++s)
    out.root.rms_by_shift.emplace_back(s, fit_rigid(poses, 0, centroid, 0, marker_shift + s).rms);
  return out;
}

}  // namespace usolver::motion
