#include "usolver/plugin/rigid_output.hpp"

#include "usolver/motion/joint_values.hpp"
#include "usolver/plugin/skeleton_bones.hpp"

namespace usolver {

namespace {

using motion::Mat3;
using motion::Vec3;

Mat3 matrix_of(const Quatf& q) { return motion::Quat(q.w, q.x, q.y, q.z).normalized().toRotationMatrix(); }

}  // namespace

void pose_values(const PoseFrame& pose, float* y) noexcept {
  for (std::size_t j = 0; j < pose.joints.size(); ++j) {
    const JointPose& p = pose.joints[j];
    const Vec3f& t = p.global_translation;
    motion::write_joint_values(matrix_of(p.global_rotation), Vec3(t.x, t.y, t.z), y + j * motion::kJointValues);
  }
}

RigidOutput::RigidOutput(const SkeletonDefinition& skeleton, fit::RigidOptions options)
    : fitter_(parents_of(skeleton), bones_of(skeleton), options),
      writer_(skeleton.parents),
      y_(skeleton.parents.size() * motion::kJointValues) {}

RigidOutput::RigidOutput(const SkeletonDefinition& skeleton, const fit::KinematicBody& actor) : RigidOutput(skeleton) {
  refiner_.emplace(actor);
}

void RigidOutput::apply(PoseFrame& pose, const float* positions_mm, const std::uint8_t* observed) noexcept {
  const int J = fitter_.body().joints();
  if (static_cast<int>(pose.joints.size()) != J) return;
  pose_values(pose, y_.data());
  if (refiner_ && positions_mm && refiner_->refine(positions_mm, observed, y_.data())) {
    writer_.write_joints(y_.data(), pose);
    return;
  }
  if (fitter_.fit(y_.data())) writer_.write_joints(y_.data(), pose);
}

}  // namespace usolver
