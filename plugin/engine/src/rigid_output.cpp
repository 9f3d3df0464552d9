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
Quatf quat_of(const Mat3& R) {
  const auto q = motion::matrix_to_quaternion(R);
  return {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
}
Vec3f vec_of(const Vec3& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())}; }

}  // namespace

RigidOutput::RigidOutput(const SkeletonDefinition& skeleton, fit::RigidOptions options)
    : parents_(parents_of(skeleton)), fitter_(parents_, bones_of(skeleton), options), y_(parents_.size() * motion::kJointValues) {}

void RigidOutput::apply(PoseFrame& pose) noexcept {
  const int J = static_cast<int>(parents_.size());
  if (static_cast<int>(pose.joints.size()) != J) return;
  for (int j = 0; j < J; ++j) {
    const JointPose& p = pose.joints[j];
    const Vec3f& t = p.global_translation;
    motion::write_joint_values(matrix_of(p.global_rotation), Vec3(t.x, t.y, t.z), &y_[j * motion::kJointValues]);
  }
  if (!fitter_.fit(y_.data())) return;
  for (int j = 0; j < J; ++j) {
    const float* v = &y_[j * motion::kJointValues];
    const Mat3 R = motion::joint_rotation(v);
    const int P = parents_[j];
    const Mat3 R_parent = P < 0 ? Mat3::Identity() : motion::joint_rotation(&y_[P * motion::kJointValues]);
    const Vec3 p = motion::joint_position_mm(v);
    const Vec3 local_t = P < 0 ? p : Vec3(fitter_.body().bone_mm[j]);
    pose.joints[j] = {quat_of(R_parent.transpose() * R), vec_of(local_t), quat_of(R), vec_of(p)};
  }
}

}  // namespace usolver
