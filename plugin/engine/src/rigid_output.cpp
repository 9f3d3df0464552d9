#include "usolver/plugin/rigid_output.hpp"

#include "usolver/motion/joint_values.hpp"

namespace usolver {

namespace {

using motion::Mat3;
using motion::Vec3;

std::vector<int> parents_of(const SkeletonDefinition& s) { return {s.parents.begin(), s.parents.end()}; }

std::vector<Vec3> bones_of(const SkeletonDefinition& s) {
  std::vector<Vec3> bones;
  for (const auto& r : s.rest_offsets) bones.emplace_back(r.x, r.y, r.z);
  bones.resize(s.parents.size(), Vec3::Zero());
  return bones;
}

Mat3 matrix_of(const Quatf& q) { return motion::Quat(q.w, q.x, q.y, q.z).normalized().toRotationMatrix(); }

}  // namespace

RigidOutput::RigidOutput(const SkeletonDefinition& skeleton, fit::RigidOptions options)
    : fitter_(parents_of(skeleton), bones_of(skeleton), options),
      writer_(skeleton.parents),
      y_(skeleton.parents.size() * motion::kJointValues) {}

void RigidOutput::apply(PoseFrame& pose) noexcept {
  const int J = fitter_.body().joints();
  if (static_cast<int>(pose.joints.size()) != J) return;
  for (int j = 0; j < J; ++j) {
    const JointPose& p = pose.joints[j];
    const Vec3f& t = p.global_translation;
    motion::write_joint_values(matrix_of(p.global_rotation), Vec3(t.x, t.y, t.z), &y_[j * motion::kJointValues]);
  }
  if (fitter_.fit(y_.data())) writer_.write_joints(y_.data(), pose);
}

}  // namespace usolver
