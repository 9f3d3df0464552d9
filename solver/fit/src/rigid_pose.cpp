#include "usolver/fit/rigid_pose.hpp"

#include <cmath>

#include "usolver/motion/joint_values.hpp"

namespace usolver::fit {

namespace {

// The bones as a body whose markers are its joints, each riding its own joint at its origin.
KinematicBody joint_body(const std::vector<int>& parents, const std::vector<Vec3>& bones_mm) {
  KinematicBody body;
  body.parents = parents;
  body.bone_mm = bones_mm;
  for (int j = 0; j < static_cast<int>(parents.size()); ++j) body.marker_joint.push_back(j);
  body.marker_mm.assign(parents.size(), Vec3::Zero());
  body.marker_sigma_mm.assign(parents.size(), Vec3::Zero());
  return body;
}

FitOptions fit_options(const RigidOptions& o) {
  FitOptions f;
  f.robust_mm = o.robust_mm;
  return f;
}

}  // namespace

RigidPoseFitter::RigidPoseFitter(const std::vector<int>& parents, const std::vector<Vec3>& bones_mm, RigidOptions options)
    : fitter_(joint_body(parents, bones_mm), fit_options(options)),
      options_(options),
      targets_(parents.size() * 3),
      finite_(parents.size()) {}

bool RigidPoseFitter::fit(float* y) {
  const int J = fitter_.body().joints();
  for (int j = 0; j < J; ++j) {
    const float* p = y + static_cast<std::size_t>(j) * motion::kJointValues + 6;
    for (int k = 0; k < 3; ++k) targets_[3 * j + k] = p[k];
    finite_[j] = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
  }
  return fitter_.refine(targets_.data(), finite_.data(), y, {options_.iterations, options_.hold});
}

void rigid_take(const std::vector<int>& parents, const std::vector<Vec3>& bones_mm, int frames, float* y, RigidOptions options) {
  RigidPoseFitter fitter(parents, bones_mm, options);
  for (int t = 0; t < frames; ++t) fitter.fit(y + static_cast<std::size_t>(t) * parents.size() * motion::kJointValues);
}

double bone_length_sd_mm(const float* y, int frames, const std::vector<int>& parents, double* mean_sd_mm) {
  const int J = static_cast<int>(parents.size());
  double worst = 0, sum = 0;
  int bones = 0;
  for (int j = 0; j < J; ++j) {
    if (parents[j] < 0) continue;
    double s = 0, s2 = 0;
    for (int t = 0; t < frames; ++t) {
      const float* f = y + static_cast<std::size_t>(t) * J * motion::kJointValues;
      const double l = (motion::joint_position_mm(f + j * motion::kJointValues) -
                        motion::joint_position_mm(f + parents[j] * motion::kJointValues)).norm();
      s += l, s2 += l * l;
    }
    const double n = std::max(frames, 1), sd = std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
    worst = std::max(worst, sd), sum += sd, ++bones;
  }
  if (mean_sd_mm) *mean_sd_mm = bones ? sum / bones : 0;
  return worst;
}

}  // namespace usolver::fit
