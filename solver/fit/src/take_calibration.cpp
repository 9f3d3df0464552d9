#include "usolver/fit/take_calibration.hpp"

#include <limits>

#include "usolver/core/errors.hpp"
#include "usolver/fit/actor_calibration.hpp"
#include "usolver/fit/guide_joints.hpp"

namespace usolver::fit {

KinematicBody calibration_template(const network::ModelInfo& info, const motion::MarkerLayout& layout,
                                   const std::vector<motion::Vec3>* skeleton_bones_mm) {
  if (layout.names() != info.markers) throw BadInputError("calibration: layout " + layout.name + "'s markers are not the model's slots");
  if (skeleton_bones_mm && skeleton_bones_mm->size() != info.joints.size())
    throw BadInputError("calibration: the given skeleton has " + std::to_string(skeleton_bones_mm->size()) + " of the profile's joints, expected " +
                        std::to_string(info.joints.size()));
  return template_body(info.joints, info.parents, skeleton_bones_mm ? flattened(*skeleton_bones_mm) : info.rest_offsets_mm, layout);
}

TakeGuides take_guides_of_poses(const network::ModelInfo& info, const motion::MarkerLayout& layout, std::vector<float> poses, int frames,
                                const std::vector<motion::Vec3>* skeleton_bones_mm, const ProportionModel* proportions) {
  TakeGuides out;
  if (skeleton_bones_mm) {
    out.bones_mm = *skeleton_bones_mm;
  } else if (proportions) {
    if (proportions->joints() != static_cast<int>(info.joints.size()))
      throw BadInputError("guides: the proportions have " + std::to_string(proportions->joints()) + " joints, expected " +
                          std::to_string(info.joints.size()));
    const Eigen::VectorXd limbs = limb_lengths_of_poses(*proportions, info.parents, poses.data(), frames);
    if (limbs.allFinite()) out.bones_mm = predict_bones(*proportions, limbs);
  }
  const KinematicBody templ = calibration_template(info, layout, out.bones_mm.empty() ? nullptr : &out.bones_mm);
  out.bones_mm = templ.bone_mm;
  out.joints_mm = guide_joints_of_poses(templ, frames, poses);
  return out;
}

TakeGuides streamed_take_guides(const network::StreamingModel& model, const network::ModelInfo& info, const motion::MarkerLayout& layout,
                                const motion::MarkerTrajectories& slotted, int first, int count,
                                const std::vector<motion::Vec3>* skeleton_bones_mm, const ProportionModel* proportions) {
  if (model.info().markers != info.markers || model.info().joints != info.joints)
    throw BadInputError("guides: the guiding model's marker slots or joints are not the calibration's (" + info.layout + ")");
  if (count < 0) count = slotted.frame_count - first;
  const std::size_t M = info.markers.size(), J = info.joints.size(), skip = static_cast<std::size_t>(first);
  TakeGuides out = take_guides_of_poses(info, layout,
                                        streamed_poses(model, slotted.positions_mm.data() + skip * M * 3, slotted.valid.data() + skip * M, count),
                                        count, skeleton_bones_mm, proportions);
  std::vector<float> stretch = std::move(out.joints_mm);
  out.joints_mm.assign(static_cast<std::size_t>(slotted.frame_count) * J * 3, std::numeric_limits<float>::quiet_NaN());
  std::copy(stretch.begin(), stretch.end(), out.joints_mm.begin() + static_cast<std::ptrdiff_t>(skip * J * 3));
  return out;
}

Actor calibrate_take(const network::ModelInfo& info, const motion::MarkerLayout& layout, const motion::MarkerTrajectories& slotted,
                          int first, int count, int picks, BodyCalibration* report,
                          const std::vector<motion::Vec3>* skeleton_bones_mm, const TakeGuides* guides) {
  const bool guided = guides && !guides->empty();
  const KinematicBody templ = calibration_template(info, layout, skeleton_bones_mm ? skeleton_bones_mm : guided ? &guides->bones_mm : nullptr);
  if (count < 0) count = slotted.frame_count - first;
  const std::size_t M = info.markers.size(), skip = static_cast<std::size_t>(first);
  CalibrationOptions options;
  options.max_frames = picks;
  options.fixed_bones = skeleton_bones_mm != nullptr;
  if (guided) {
    if (guides->joints_mm.size() != static_cast<std::size_t>(slotted.frame_count) * info.joints.size() * 3)
      throw BadInputError("calibration: the guides hold " + std::to_string(guides->joints_mm.size()) + " floats, expected " +
                          std::to_string(slotted.frame_count) + " frames of " + std::to_string(info.joints.size()) + " joints * 3");
    options.guide_joints_mm = guides->joints_mm.data() + skip * info.joints.size() * 3;
  }
  BodyCalibration own;
  if (!report) report = &own;
  Actor actor = calibrate_actor(templ, info.joints, info.skeleton_profile, layout, slotted.positions_mm.data() + skip * M * 3,
                                          slotted.valid.data() + skip * M, count, options, report);
  if (!report->implausible.empty())
    throw BadInputError("calibration: this take's markers give no plausible actor: " + report->implausible);
  return actor;
}

}  // namespace usolver::fit
