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

std::vector<float> streamed_take_guides(const network::StreamingModel& model, const network::ModelInfo& info,
                                        const motion::MarkerLayout& layout, const motion::MarkerTrajectories& slotted, int first, int count,
                                        const std::vector<motion::Vec3>* skeleton_bones_mm) {
  if (model.info().markers != info.markers || model.info().joints != info.joints)
    throw BadInputError("guides: the guiding model's marker slots or joints are not the calibration's (" + info.layout + ")");
  if (count < 0) count = slotted.frame_count - first;
  const std::size_t M = info.markers.size(), J = info.joints.size(), skip = static_cast<std::size_t>(first);
  const std::vector<float> stretch = streamed_guide_joints(model, calibration_template(info, layout, skeleton_bones_mm),
                                                           slotted.positions_mm.data() + skip * M * 3, slotted.valid.data() + skip * M, count);
  std::vector<float> all(static_cast<std::size_t>(slotted.frame_count) * J * 3, std::numeric_limits<float>::quiet_NaN());
  std::copy(stretch.begin(), stretch.end(), all.begin() + static_cast<std::ptrdiff_t>(skip * J * 3));
  return all;
}

Actor calibrate_take(const network::ModelInfo& info, const motion::MarkerLayout& layout, const motion::MarkerTrajectories& slotted,
                          int first, int count, int picks, BodyCalibration* report,
                          const std::vector<motion::Vec3>* skeleton_bones_mm, const std::vector<float>* guide_joints_mm) {
  const KinematicBody templ = calibration_template(info, layout, skeleton_bones_mm);
  if (count < 0) count = slotted.frame_count - first;
  const std::size_t M = info.markers.size(), skip = static_cast<std::size_t>(first);
  CalibrationOptions options;
  options.max_frames = picks;
  options.fixed_bones = skeleton_bones_mm != nullptr;
  if (guide_joints_mm && !guide_joints_mm->empty()) {
    if (guide_joints_mm->size() != static_cast<std::size_t>(slotted.frame_count) * info.joints.size() * 3)
      throw BadInputError("calibration: the guides hold " + std::to_string(guide_joints_mm->size()) + " floats, expected " +
                          std::to_string(slotted.frame_count) + " frames of " + std::to_string(info.joints.size()) + " joints * 3");
    options.guide_joints_mm = guide_joints_mm->data() + skip * info.joints.size() * 3;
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
