#include "usolver/motion/skeleton.hpp"

#include <stdexcept>

namespace usolver::motion {

int Skeleton::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (names[i] == name) return i;
  return -1;
}

int Skeleton::at(const std::string& name) const {
  const int i = find(name);
  if (i < 0) throw std::out_of_range("the skeleton has no joint '" + name + "'");
  return i;
}

void forward_kinematics(const Skeleton& skeleton, const Vec3& p_W_root_mm, const Quat* local,
                        GlobalPose& out) {
  const int n = skeleton.size();
  out.R_WJ.resize(n);
  out.p_WJ.resize(n);
  for (int j = 0; j < n; ++j) {
    const Mat3 L = local[j].toRotationMatrix();
    const int p = skeleton.parents[j];
    if (p < 0) {
      out.R_WJ[j] = L;
      out.p_WJ[j] = p_W_root_mm + skeleton.offsets_mm[j];
    } else {
      out.R_WJ[j] = out.R_WJ[p] * L;
      out.p_WJ[j] = out.p_WJ[p] + out.R_WJ[p] * skeleton.offsets_mm[j];
    }
  }
}

}  // namespace usolver::motion
