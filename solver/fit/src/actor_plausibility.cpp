#include "usolver/fit/actor_plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace usolver::fit {
namespace {

std::string mm(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f mm", v);
  return text;
}

}  // namespace

std::string bone_implausibility(const KinematicBody& body, const KinematicBody& templ, const std::vector<std::string>& joints,
                                const PlausibilityLimits& limits) {
  for (int j = 1; j < templ.joints() && j < body.joints(); ++j) {
    const double t = templ.bone_mm[j].norm(), b = body.bone_mm[j].norm();
    if (t < limits.min_judged_bone_mm) continue;
    const double ratio = b / t;
    if (!(ratio >= limits.min_bone_ratio && ratio <= limits.max_bone_ratio)) {
      char text[160];
      std::snprintf(text, sizeof text, " is %.0f mm, %.2f of the template's %.0f mm (expected %.2f..%.2f)", b, ratio, t,
                    limits.min_bone_ratio, limits.max_bone_ratio);
      return "bone " + (static_cast<std::size_t>(j) < joints.size() ? joints[j] : std::to_string(j)) + text;
    }
  }
  return {};
}

std::string implausibility(const KinematicBody& body, const KinematicBody& templ, const std::vector<std::string>& joints,
                           const std::vector<double>& marker_residual_mm, const float* xyz_mm,
                           const std::uint8_t* observed, const std::vector<int>& picked, const PlausibilityLimits& limits) {
  const int M = templ.markers();
  for (int f : picked) {
    const float* p = xyz_mm + static_cast<std::size_t>(f) * M * 3;
    const std::uint8_t* seen = observed + static_cast<std::size_t>(f) * M;
    double spread = 0;
    for (int a = 0; a < M; ++a) {
      if (!seen[a]) continue;
      const Eigen::Vector3d pa(p[a * 3], p[a * 3 + 1], p[a * 3 + 2]);
      if (!pa.allFinite() || pa.norm() > limits.max_distance_mm)
        return "a marker " + mm(pa.norm()) + " from the origin: outside any capture volume";
      for (int b = a + 1; b < M; ++b)
        if (seen[b]) spread = std::max(spread, (pa - Eigen::Vector3d(p[b * 3], p[b * 3 + 1], p[b * 3 + 2])).norm());
    }
    if (spread > limits.max_spread_mm) return "markers " + mm(spread) + " apart in one frame: more than one body can reach";
    if (spread < limits.min_spread_mm) return "every marker within " + mm(spread) + " in one frame: not a body's markers";
  }
  std::vector<double> seen;
  for (double r : marker_residual_mm)
    if (r >= 0) seen.push_back(std::isfinite(r) ? r : 1e30);
  if (!seen.empty()) {
    std::nth_element(seen.begin(), seen.begin() + static_cast<std::ptrdiff_t>(seen.size() / 2), seen.end());
    const double median = seen[seen.size() / 2];
    if (median > limits.max_median_residual_mm)
      return "median marker residual " + mm(median) + " (at most " + mm(limits.max_median_residual_mm) +
             "): the markers are not this skeleton's";
  }
  return bone_implausibility(body, templ, joints, limits);
}

}  // namespace usolver::fit
