#pragma once
// Calibrates a subject's bones and marker placements from a stretch of their own capture.
#include <cstdint>
#include <vector>

#include "usolver/fit/kinematic_fit.hpp"

namespace usolver::fit {

struct CalibrationOptions {
  int passes = 1;             ///< each: track the frames with the body so far, then bundle-adjust
  int iterations = 15;        ///< Levenberg-Marquardt iterations over poses and body together
  int max_frames = 40;        ///< frames used, spread evenly over the stretch
  double residual_mm = 10;    ///< expected marker noise: weighs the data against the priors
  double bone_sigma = 0.15;   ///< prior: a bone's length within this fraction of the template's (plus 10 mm)
  double bone_across_mm = 5;  ///< and its end within this of the template's direction
};

/// Bundle adjustment over a stretch of `frames` frames (markers * 3 floats and markers flags
/// each): the poses of up to max_frames of them (started by the per-frame fit with the template)
/// and the bone offsets b_j and marker offsets o_m together, robust to outliers, with Gaussian
/// priors around the template (marker_sigma_mm, bone_sigma): what the frames do not pin down
/// (a joint's twist that no marker shows, say) stays as the template has it.
KinematicBody calibrate_body(const KinematicBody& template_body, const float* xyz_mm, const std::uint8_t* observed,
                             int frames, const FitOptions& fit = {}, const CalibrationOptions& options = {});

}  // namespace usolver::fit
