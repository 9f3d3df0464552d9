#include "usolver/motion/take_comparison.hpp"

#include <algorithm>
#include <cmath>

namespace usolver::motion {
namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * static_cast<double>(v.size()))));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

std::vector<JointAgreement> compare_takes(const Take& a, const Take& b, const std::vector<std::string>& b_names,
                                          int b_frame_shift) {
  const Skeleton& sa = a.skeleton;
  const Skeleton& sb = b.skeleton;
  std::vector<int> in_a(sb.size());
  for (int j = 0; j < sb.size(); ++j) in_a[j] = sa.find(b_names[j]);
  // A chain matches when every joint on it maps and has the same rest offset.
  std::vector<char> chain(sb.size(), 0), bone(sb.size(), 0);
  for (int j = 0; j < sb.size(); ++j) {
    if (in_a[j] < 0) continue;
    const Vec3 &oa = sa.offsets_mm[in_a[j]], &ob = sb.offsets_mm[j];
    const bool offset_same = (oa - ob).norm() < 0.5 || j == 0;
    const int p = sb.parents[j];
    chain[j] = offset_same && (p < 0 || chain[p]);
    bone[j] = p >= 0 && in_a[p] >= 0 && std::abs(oa.norm() - ob.norm()) < 0.5 && oa.norm() > 1.0;
  }
  std::vector<std::vector<double>> pos(sb.size()), bon(sb.size());
  GlobalPose pa, pb;
  const int frames = std::min(a.motion.frame_count(), b.motion.frame_count() - b_frame_shift);
  for (int f = 0; f < frames; ++f) {
    forward_kinematics(sa, a.motion.root_mm[f], a.motion.frame_local(f, sa.size()), pa);
    forward_kinematics(sb, b.motion.root_mm[f + b_frame_shift], b.motion.frame_local(f + b_frame_shift, sb.size()), pb);
    for (int j = 0; j < sb.size(); ++j) {
      if (in_a[j] < 0) continue;
      if (chain[j]) pos[j].push_back((pa.p_WJ[in_a[j]] - pb.p_WJ[j]).norm());
      if (bone[j]) {
        const int p = sb.parents[j];
        const Vec3 va = pa.p_WJ[in_a[j]] - pa.p_WJ[sa.parents[in_a[j]]];
        const Vec3 vb = pb.p_WJ[j] - pb.p_WJ[p];
        bon[j].push_back((va - vb).norm());
      }
    }
  }
  std::vector<JointAgreement> out;
  for (int j = 0; j < sb.size(); ++j) {
    if (in_a[j] < 0) continue;
    JointAgreement g;
    g.joint = b_names[j];
    g.same_rest_chain = chain[j];
    g.position_p50_mm = percentile(pos[j], 0.5);
    g.position_max_mm = pos[j].empty() ? 0 : *std::max_element(pos[j].begin(), pos[j].end());
    g.bone_p50_mm = percentile(bon[j], 0.5);
    g.bone_p99_mm = percentile(bon[j], 0.99);
    g.bone_max_mm = bon[j].empty() ? 0 : *std::max_element(bon[j].begin(), bon[j].end());
    out.push_back(g);
  }
  return out;
}

}  // namespace usolver::motion
