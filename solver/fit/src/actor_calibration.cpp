#include "usolver/fit/actor_calibration.hpp"

#include "usolver/fit/actor_plausibility.hpp"

namespace usolver::fit {

Actor calibrate_actor(const KinematicBody& templ, const std::vector<std::string>& joints, const std::string& skeleton,
                      const motion::MarkerLayout& layout, const float* xyz_mm, const std::uint8_t* observed, int frames,
                      const CalibrationOptions& options, BodyCalibration* report) {
  BodyCalibration cal = calibrate_body(templ, xyz_mm, observed, frames, {}, options);
  if (!cal.frames.empty()) {
    std::vector<double> marker_residual;  // markers the picked frames never saw: -1, not judged
    for (const auto& r : cal.residuals) marker_residual.push_back(r.frames > 0 ? r.median_mm : -1.0);
    cal.implausible = implausibility(cal.body, templ, joints, marker_residual, xyz_mm, observed, cal.frames);
  }
  Actor a;
  a.skeleton = skeleton;
  a.layout = layout.name;
  a.joints = joints;
  a.markers = layout.names();
  a.body = cal.body;
  a.rms_mm = cal.rms_mm;
  for (int m = 0; m < templ.markers(); ++m) {
    a.residual_mm.push_back(cal.residuals[m].rms_mm);
    a.poorly_constrained.push_back(cal.markers[m].poorly_constrained);
  }
  for (const auto& b : cal.bones) a.bone_poorly_constrained.push_back(b.poorly_constrained);
  if (report) *report = std::move(cal);
  return a;
}

}  // namespace usolver::fit
