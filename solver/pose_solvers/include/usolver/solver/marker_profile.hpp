#pragma once
#include <string>
#include <utility>
#include <vector>

#include "usolver/wire/skeleton_definition.hpp"

namespace usolver {

/// A weighted combination of marker slots: sum of w * p_WM, weights summing to 1.
using MarkerBlend = std::vector<std::pair<int, float>>;

/// How the cluster solver places and orients one joint (the profile file: solver/profiles/cmu41.json).
struct ClusterJoint {
  MarkerBlend position;  ///< the joint's rotation centre
  MarkerBlend aim;       ///< a point the joint's +Y axis points to (along the bone)
  MarkerBlend lateral_from, lateral_to;  ///< +X is this direction made orthogonal to +Y
};

/// A subject profile: the marker set (slot order), the solved skeleton, and the cluster
/// solver's joint definitions. Loaded once, then read-only.
struct MarkerProfile {
  std::string name;
  std::vector<std::string> markers;  ///< canonical labels, no subject prefix
  SkeletonDefinition skeleton;       ///< joint names, parents, nominal rest offsets (mm)
  std::vector<ClusterJoint> cluster; ///< one per skeleton joint
};

/// Reads a profile JSON; throws BadInputError naming the file and the offending entry.
MarkerProfile load_marker_profile(const std::string& path);

/// The profile shipped with usolver (solver/profiles/cmu41.json): the CMU 41-marker set.
std::string default_profile_path();

}  // namespace usolver
