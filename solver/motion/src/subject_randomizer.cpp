#include "usolver/motion/subject_randomizer.hpp"

#include <algorithm>

namespace usolver::motion {

SubjectSample reference_subject(const MarkerLayout& layout, int joints) {
  SubjectSample s;
  s.offset_scale.assign(joints, 1.0);
  for (const auto& m : layout.markers) s.marker_offset_mm.push_back(m.offset_mm);
  return s;
}

SubjectSample sample_subject(const RandomizationConfig& c, const MarkerLayout& layout, const BoundLayout& bound,
                             const std::vector<Vec3>& rest, const std::vector<int>& parents, Rng& rng) {
  const int joints = static_cast<int>(rest.size());
  SubjectSample s;
  s.root_scale = rng.uniform(1 - c.body_scale, 1 + c.body_scale);
  s.offset_scale.resize(joints);
  for (int j = 0; j < joints; ++j) s.offset_scale[j] = s.root_scale * rng.uniform(1 - c.bone_scale, 1 + c.bone_scale);
  std::vector<int> first_child(joints, -1);
  for (int j = joints - 1; j > 0; --j) first_child[parents[j]] = j;
  for (int m = 0; m < bound.size(); ++m) {
    const MarkerPlacement& p = layout.markers[m];
    const int j = bound.joint[m];
    const int child = first_child[j];
    // The marker moves with its segment's length, then by the spread real placements show.
    Vec3 o = p.offset_mm * (child >= 0 ? s.offset_scale[child] : s.root_scale);
    const double sigma = p.sigma_mm * c.marker_spread;
    for (int k = 0; k < 3; ++k) o[k] += std::clamp(rng.normal() * sigma, -2 * sigma, 2 * sigma);
    if (p.slide_mm > 0 && child >= 0 && rest[child].norm() > 1e-6)
      o += rest[child].normalized() * rng.uniform(-p.slide_mm, p.slide_mm) * c.marker_spread;
    s.marker_offset_mm.push_back(o);
  }
  return s;
}

}  // namespace usolver::motion
