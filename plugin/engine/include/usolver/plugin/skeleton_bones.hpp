#pragma once
// A wire SkeletonDefinition's tree and bones as the kinematic fit takes them.
#include <vector>

#include "usolver/motion/skeleton.hpp"
#include "usolver/wire/skeleton_definition.hpp"

namespace usolver {

/// Each joint's parent (-1: the root).
inline std::vector<int> parents_of(const SkeletonDefinition& s) { return {s.parents.begin(), s.parents.end()}; }

/// Each joint's rest offset from its parent (mm, the parent's frame); a joint without one: zero.
inline std::vector<motion::Vec3> bones_of(const SkeletonDefinition& s) {
  std::vector<motion::Vec3> bones;
  for (const auto& r : s.rest_offsets) bones.emplace_back(r.x, r.y, r.z);
  bones.resize(s.parents.size(), motion::Vec3::Zero());
  return bones;
}

}  // namespace usolver
