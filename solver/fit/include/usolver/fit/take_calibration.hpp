#pragma once
// usolver-calibrate's calibration of a take's actor, in a model's skeleton and slots: what
// usolver-calibrate, usolver-solve --calibrate and usolver-eval run (no LibTorch).
#include <vector>

#include "usolver/fit/actor.hpp"
#include "usolver/fit/body_calibration.hpp"
#include "usolver/fit/proportions.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/marker_trajectories.hpp"
#include "usolver/network/model_info.hpp"
#include "usolver/network/streaming_model.hpp"

namespace usolver::fit {

/// The template a take's calibration starts from: info's reference skeleton (or
/// `skeleton_bones_mm`, the profile's J bones of a stage's own skeleton) with `layout`'s markers.
/// Throws BadInputError when the layout's markers are not info's slots or the bones not its joints.
KinematicBody calibration_template(const network::ModelInfo& info, const motion::MarkerLayout& layout,
                                   const std::vector<motion::Vec3>* skeleton_bones_mm = nullptr);

/// Another solver's joints over a take, rigid on one skeleton: what guides calibrate_take.
struct TakeGuides {
  std::vector<float> joints_mm;       ///< slotted's frames * J * 3, mm world; NaN on frames it does not guide
  std::vector<motion::Vec3> bones_mm; ///< the profile's bones (J, root 0) the joints are rigid on: the calibration's template bones
  bool empty() const { return joints_mm.empty(); }
};

/// `poses` (frames * J * 9 in the window Y layout, a network's of a whole stretch) made rigid on
/// one skeleton: `skeleton_bones_mm` when given (a stage's own), else the bones `proportions`
/// predicts from the poses' own limb lengths (the median thigh, shank, upper arm and forearm),
/// else info's reference skeleton. TakeGuides of those frames only.
TakeGuides take_guides_of_poses(const network::ModelInfo& info, const motion::MarkerLayout& layout, std::vector<float> poses, int frames,
                                const std::vector<motion::Vec3>* skeleton_bones_mm = nullptr, const ProportionModel* proportions = nullptr);

/// The guides usolver-calibrate, usolver-solve --calibrate and usolver-eval give calibrate_take:
/// the poses `model` (a causal model, run without LibTorch) streams over frames [first, first +
/// count) of `slotted` (fit::streamed_poses), made rigid on one skeleton as take_guides_of_poses
/// makes them (docs/calibration.md "Proportions"). Throws BadInputError
/// when the model's slots or joints are not info's.
TakeGuides streamed_take_guides(const network::StreamingModel& model, const network::ModelInfo& info, const motion::MarkerLayout& layout,
                                const motion::MarkerTrajectories& slotted, int first = 0, int count = -1,
                                const std::vector<motion::Vec3>* skeleton_bones_mm = nullptr, const ProportionModel* proportions = nullptr);

/// usolver-calibrate's calibration of the actor in frames [first, first + count) of `slotted`
/// (info.markers order; count < 0: to the end), with `layout` (a layout model) as the prior on
/// marker offsets and info's reference skeleton as the template; `picks` frames for pose variety.
/// `skeleton_bones_mm` (the profile's bones, J of them, as motion::profile_bones_of_file gives a
/// stage's own skeleton): those bones are the actor's, and only its markers are calibrated.
/// `guides` (streamed_take_guides; CalibrationOptions::guide_joints_mm): another solver's joints
/// guide the calibration, which starts from their bones unless `skeleton_bones_mm` is given (null
/// or empty: the markers alone, from info's reference skeleton). Throws BadInputError saying why
/// when the markers give no plausible actor (actor_plausibility.hpp).
Actor calibrate_take(const network::ModelInfo& info, const motion::MarkerLayout& layout, const motion::MarkerTrajectories& slotted,
                    int first = 0, int count = -1, int picks = 60, BodyCalibration* report = nullptr,
                    const std::vector<motion::Vec3>* skeleton_bones_mm = nullptr, const TakeGuides* guides = nullptr);

}  // namespace usolver::fit
