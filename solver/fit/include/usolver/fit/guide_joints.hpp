#pragma once
// What guides a calibration (CalibrationOptions::guide_joints_mm): a network's poses of the
// stretch, made one rigid skeleton on the template's bones, and their joints. The markers alone
// do not say where the joints are on takes that are not ranges of motion (docs/calibration.md).
#include <cstdint>
#include <vector>

#include "usolver/fit/kinematic_body.hpp"
#include "usolver/network/streaming_model.hpp"

namespace usolver::fit {

/// poses: frames * J * 9 (the window Y layout: 6D of R_WJ, then p_WJ mm, world) of templ's
/// joints, a network's own, rewritten in place as the rigid pose on templ's bones
/// (RigidPoseFitter). Returns each frame's joint positions, frames * J * 3 floats, mm world; NaN
/// for a frame whose pose has fewer than 4 finite joints (it guides nothing).
std::vector<float> guide_joints_of_poses(const KinematicBody& templ, int frames, std::vector<float>& poses);

/// A causal model's poses of a stretch (no LibTorch): the stretch streamed through it
/// (solve_next_frame) forwards and backwards in time, the two poses of each frame averaged.
/// xyz_mm: frames * markers * 3 (mm, world, the model's slots), observed: frames * markers;
/// returns frames * J * 9 in the window Y layout.
std::vector<float> streamed_poses(const network::StreamingModel& model, const float* xyz_mm, const std::uint8_t* observed, int frames);

/// The guides a causal model gives a stretch: streamed_poses, then guide_joints_of_poses. Offline only: a frame's guide sees the whole stretch. xyz_mm: frames *
/// markers * 3 (mm, world, the model's slots), observed: frames * markers. Throws BadInputError
/// when the model's markers or joints are not templ's.
std::vector<float> streamed_guide_joints(const network::StreamingModel& model, const KinematicBody& templ, const float* xyz_mm,
                                         const std::uint8_t* observed, int frames);

}  // namespace usolver::fit
