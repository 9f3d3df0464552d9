#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "usolver/wire/timecode.hpp"
#include "usolver/wire/vec.hpp"

namespace usolver {

/// One joint of a solved pose. Local = relative to the parent joint (root: to W). Lengths and
/// axes are those of the output profile named in the SkeletonDefinition: for `raw`, mm in the
/// capture frame W (see output_profile.hpp).
struct JointPose {
  Quatf local_rotation;      ///< R_PJ: joint frame -> parent frame
  Vec3f local_translation;   ///< p_PJ, profile length unit, in the parent frame
  Quatf global_rotation;     ///< R_WJ: joint frame -> world
  Vec3f global_translation;  ///< p_WJ, profile length unit, in the world frame
};

/// The solved pose of one subject at one source frame, with the pipeline's timestamps
/// (host clock, ns since Unix epoch).
struct PoseFrame {
  std::string subject;
  std::uint64_t skeleton_version = 0;
  std::int64_t frame_number = 0;
  std::optional<Timecode> timecode;
  std::uint64_t capture_time_ns = 0;
  std::uint64_t receive_time_ns = 0;
  std::uint64_t solve_start_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::uint16_t lookahead_frames = 0;
  std::vector<JointPose> joints;
  std::vector<float> confidence;  ///< per joint, 0..1
  float quality = 0.f;            ///< per frame, 0..1
};

}  // namespace usolver
