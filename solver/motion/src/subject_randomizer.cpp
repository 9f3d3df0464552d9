#include "usolver/motion/subject_randomizer.hpp"

#include <algorithm>
#include <cmath>

namespace usolver::motion {

SubjectSample reference_subject(const MarkerLayout& layout, int joints) {
  SubjectSample s;
  s.offset_scale.assign(joints, 1.0);
  for (const auto& m : layout.markers) s.marker_offset_mm.push_back(m.offset_mm);
  return s;
}

bool is_right_twin(const MarkerLayout& layout, const std::string& name) {
  if (name.size() < 2 || name[0] != 'R') return false;
  const std::string twin = "L" + name.substr(1);
  for (const auto& m : layout.markers)
    if (m.name == twin) return true;
  return false;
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
  // One common draw per group, in the group's order.
  std::vector<Vec3> common(layout.groups.size());
  for (auto& g : common)
    for (int k = 0; k < 3; ++k) g[k] = rng.normal();
  for (int m = 0; m < bound.size(); ++m) {
    const MarkerPlacement& p = layout.markers[m];
    const int j = bound.joint[m];
    const int child = first_child[j];
    Vec3 shared = Vec3::Zero(), z = Vec3::Zero();
    for (std::size_t g = 0; g < layout.groups.size(); ++g)
      if (layout.groups[g].name == p.group) {
        shared = layout.groups[g].shared;
        z = common[g];
        if (layout.groups[g].mirror_y && is_right_twin(layout, p.name)) z.y() = -z.y();
      }
    Vec3 o = p.offset_mm * (child >= 0 ? s.offset_scale[child] : s.root_scale);
    for (int k = 0; k < 3; ++k) {
      const double sigma = p.sigma_mm[k] * c.marker_spread * s.root_scale;
      const double d = std::sqrt(shared[k]) * z[k] + std::sqrt(1 - shared[k]) * rng.normal();
      o[k] += sigma * std::clamp(d, -2.5, 2.5);
    }
    s.marker_offset_mm.push_back(o);
  }
  return s;
}

}  // namespace usolver::motion
