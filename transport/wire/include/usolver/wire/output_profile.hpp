#pragma once
// Output profiles: the units, axes and handedness a receiver gets, chosen per publisher.
//
// The solver works in the capture frame W (raw): millimetres, Z up, right-handed, and the
// profiles take +X_W as forward and +Y_W as left. The other profiles are W under a signed axis
// permutation M (a reflection, det M = -1, so they are left-handed) and a length scale s:
//   unreal: cm, Z up, X forward, Y right:  p' = 0.1 (x, -y, z)
//   unity:  m,  Y up, Z forward, X right:  p' = 0.001 (-y, z, x)
// A rotation R becomes M R M^T; for a quaternion (w, v) that is (w, det(M) M v), because the
// rotation axis is a pseudovector. docs/embedding.md has the derivation.
#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "usolver/wire/pose_frame.hpp"
#include "usolver/wire/skeleton_definition.hpp"

namespace usolver {

enum class OutputProfile { raw, unreal, unity };

std::optional<OutputProfile> parse_output_profile(std::string_view name) noexcept;
std::string_view to_string(OutputProfile profile) noexcept;

/// The axis change of one profile: component i of p' is sign[i] * p[axis[i]] * scale.
struct ProfileAxes {
  std::array<int, 3> axis;
  std::array<float, 3> sign;
  float scale;                  ///< profile length units per millimetre
  std::string_view length_unit, up_axis, handedness;
};

const ProfileAxes& axes_of(OutputProfile profile) noexcept;

/// A position p_W in mm, in the profile's frame and unit.
Vec3f to_profile(const ProfileAxes& axes, Vec3f p_mm) noexcept;
/// A rotation between frames expressed in W, in the profile's frame.
Quatf to_profile(const ProfileAxes& axes, Quatf q) noexcept;

/// Converts raw skeletons and poses to one profile. The unreal profile also orders joints as
/// Live Link wants them: every parent before its children, the root first with parent -1; the
/// other profiles keep the solver's order (already parent-first for the shipped skeletons).
class ProfileConverter {
 public:
  ProfileConverter(OutputProfile profile, const SkeletonDefinition& raw);

  OutputProfile profile() const noexcept { return profile_; }
  /// The converted definition, `profile` and units stamped; `version` left to the caller.
  const SkeletonDefinition& skeleton() const noexcept { return skeleton_; }
  /// Converts a raw pose of the raw skeleton in place; no allocation once `pose` is sized.
  void convert(PoseFrame& pose);

 private:
  OutputProfile profile_;
  SkeletonDefinition skeleton_;
  std::vector<int> source_of_;  // new joint index -> raw joint index
  std::vector<JointPose> scratch_;
  std::vector<float> scratch_confidence_;
};

/// Joint order with every parent before its children (depth first from the roots, children in
/// their original order): new index -> old index. Throws BadInputError on a cycle.
std::vector<int> parent_first_order(const std::vector<std::int16_t>& parents);

}  // namespace usolver
