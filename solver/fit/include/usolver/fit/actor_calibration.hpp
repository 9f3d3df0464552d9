#pragma once
// An actor calibrated from a take's markers alone: calibrate_body on a template, named.
#include <string>
#include <vector>

#include "usolver/fit/actor.hpp"
#include "usolver/fit/body_calibration.hpp"

namespace usolver::fit {

/// Calibrates `templ` (template_body of `joints` and `layout`) on `frames` frames of markers in
/// the layout's slot order (mm, world) and returns the actor; `report`, when given, gets the
/// calibration's residuals and constraints, and says when the actor cannot be a person's
/// (BodyCalibration::implausible): the caller decides not to use it.
Actor calibrate_actor(const KinematicBody& templ, const std::vector<std::string>& joints, const std::string& skeleton,
                      const motion::MarkerLayout& layout, const float* xyz_mm, const std::uint8_t* observed, int frames,
                      const CalibrationOptions& options = {}, BodyCalibration* report = nullptr);

}  // namespace usolver::fit
