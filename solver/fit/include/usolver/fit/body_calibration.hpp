#pragma once
// Calibrates an actor's bones and marker placements from a stretch of their own capture, from
// the markers alone (no solve given): bundle adjustment over frames picked for pose variety.
#include <cstdint>
#include <string>
#include <vector>

#include "usolver/fit/kinematic_fit.hpp"

namespace usolver::fit {

struct CalibrationOptions {
  int passes = 1;             ///< each: track the frames with the body so far, then bundle-adjust
  int iterations = 15;        ///< Levenberg-Marquardt iterations over poses and body together
  int max_frames = 40;        ///< frames used, picked for pose variety over the stretch
  double residual_mm = 10;    ///< expected marker noise: weighs the data against the priors
  double bone_sigma = 0.15;   ///< prior: a bone's length within this fraction of the template's (plus 10 mm)
  double bone_across_mm = 5;  ///< and its end within this of the template's direction
  /// The template's bones are the actor's (a stage's own skeleton calibration): held to within a
  /// micrometre, only the markers are calibrated.
  bool fixed_bones = false;
  /// Poorly constrained: a marker offset whose posterior standard deviation stays above this
  /// fraction of its prior's (on average over its axes), a bone length whose posterior with every
  /// prior ten times wider does: the priors, not the markers, decided it.
  double poorly_constrained = 0.75;
  /// Guides (not owned): per frame of the stretch, every joint's position as another solver (a
  /// network) places it, frames * joints * 3 floats, mm world, NaN where it has none. Each joint
  /// but the root then rides its own marker at offset 0, observed there: where the markers alone
  /// leave a joint free (a knee along its axis), the guide decides (docs/calibration.md).
  const float* guide_joints_mm = nullptr;
  /// What one guide weighs against one marker. Half: on the real takes ik with the actor was
  /// 19.6 / 44.4 / 24.9 mm against 19.2 / 45.4 / 25.0 at 1, and the synthetic actors' bones 12.8
  /// against 13.7 mm (usolver-eval --actor-error and --calibration-error 0 --max-takes 8; 0.25:
  /// 20.1 / 45.7 / 24.8 and 12.2; 2: 19.3 / 45.4 / 25.3 and 14.0; docs/calibration.md).
  double guide_weight = 0.5;
};

/// How well the take pinned down one marker offset or bone.
struct Constraint {
  Vec3 prior_sigma_mm = Vec3::Zero();      ///< per axis (bones: along, across, across)
  Vec3 posterior_sigma_mm = Vec3::Zero();  ///< the same axes, after the frames
  bool poorly_constrained = false;
};

struct MarkerResidual {
  double rms_mm = 0;     ///< RMS over the picked frames where it was seen, robust inliers and outliers alike
  double median_mm = 0;  ///< median distance over those frames: what shifted or swapped frames do not move
  int frames = 0;        ///< picked frames it was seen in
};

struct BodyCalibration {
  KinematicBody body;
  std::vector<int> frames;               ///< the picked frames (0-based within the stretch), in order
  std::vector<MarkerResidual> residuals; ///< per marker
  std::vector<Constraint> markers;       ///< per marker offset
  std::vector<Constraint> bones;         ///< per joint (the root's is empty)
  double rms_mm = 0;                     ///< over every seen marker of every picked frame
  std::string implausible;               ///< why the body cannot be a person's (actor_plausibility.hpp); "" = it can
};

/// Bundle adjustment over a stretch of `frames` frames (markers * 3 floats and markers flags
/// each): the poses of up to max_frames of them and the bone offsets b_j and marker offsets o_m
/// together, robust to outliers, with Gaussian priors around the template (marker_sigma_mm per
/// axis, bone_sigma): what the frames do not pin down (a joint's twist that no marker shows, say)
/// stays as the template has it, and is reported as poorly constrained. The frames are picked
/// greedily for the most different poses (the template's own track of the stretch): a range of
/// motion pins the joint centres, as a functional calibration does.
BodyCalibration calibrate_body(const KinematicBody& template_body, const float* xyz_mm, const std::uint8_t* observed,
                               int frames, const FitOptions& fit = {}, const CalibrationOptions& options = {});

}  // namespace usolver::fit
