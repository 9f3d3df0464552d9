#include "usolver/fit/detail/body_pose.hpp"

#include "usolver/motion/rotation.hpp"

namespace usolver::fit::detail {

void BodyPose::forward(const KinematicBody& body) {
  R[0] = local[0];
  p[0] = root;
  for (int j = 1; j < body.joints(); ++j) {
    const int P = body.parents[j];
    R[j] = R[P] * local[j];
    p[j] = p[P] + R[P] * body.bone_mm[j];
  }
}

// A world rotation w at joint j with its parent held is the local change exp(R_P^T w) L_j;
// computed from the globals before the step, which is exact to first order.
void BodyPose::apply(const KinematicBody& body, const double* d) {
  root += Vec3(d[0], d[1], d[2]);
  local[0] = motion::axis_angle_to_matrix(Vec3(d[3], d[4], d[5])) * local[0];
  for (int j = 1; j < body.joints(); ++j)
    local[j] = motion::axis_angle_to_matrix(R[body.parents[j]].transpose() * Vec3(d[3 + 3 * j], d[4 + 3 * j], d[5 + 3 * j])) * local[j];
  forward(body);
}

std::vector<std::vector<int>> ancestor_chains(const std::vector<int>& parents) {
  std::vector<std::vector<int>> chain(parents.size());
  for (int j = 0; j < static_cast<int>(parents.size()); ++j)
    for (int a = j; a >= 0; a = parents[a]) chain[j].push_back(a);
  return chain;
}

}  // namespace usolver::fit::detail
