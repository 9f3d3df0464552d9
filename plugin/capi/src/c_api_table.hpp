#pragma once
// Between the library's two halves: c_api_entry.cpp (built for the baseline x86-64) chooses the
// table, c_api.cpp (built for the project's instruction set) implements the working one.
#include <cstddef>
#include <cstdint>
#include <string>

#include "usolver.h"

namespace usolver::c_abi {

/// The working table of ABI version 1, 2 or 3; only to be returned where missing_cpu_features() is "".
const usolver_api* working_api(std::uint32_t abi_version);

/// usolver_options' defaults, for every table.
void default_options(usolver_options* out);

/// sizeof(usolver_options) in ABI 1 (it ended with poses_queued).
inline constexpr std::uint32_t options_size_v1 = offsetof(usolver_options, max_subjects);
/// ... and in ABI 2 (it ended with max_subjects).
inline constexpr std::uint32_t options_size_v2 = offsetof(usolver_options, online_calibration);
/// usolver_counters before subjects_dropped (ABI 2's, and ABI 3's first).
inline constexpr std::uint32_t counters_size_v2 = offsetof(usolver_counters, subjects_dropped);
/// usolver_calibration before reason (ABI 3's first).
inline constexpr std::uint32_t calibration_size_v3 = offsetof(usolver_calibration, reason);
/// sizeof(usolver_pose) in ABI 2 (it ended with confidence).
inline constexpr std::uint32_t pose_size_v2 = offsetof(usolver_pose, skeleton_version);
/// sizeof(usolver_api) in ABI 2 (it ended with last_error).
inline constexpr std::uint32_t api_size_v2 = offsetof(usolver_api, get_subject_skeleton);

/// Why options are out of range (threads 1..64, frames_in_flight and poses_queued 1..65536,
/// max_subjects 1..1024, lookahead_frames >= 0), or "".
std::string options_problem(const usolver_options& o);

}  // namespace usolver::c_abi
