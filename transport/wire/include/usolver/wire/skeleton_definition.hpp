#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "usolver/wire/vec.hpp"

namespace usolver {

/// The hierarchy poses index into; a receiver re-reads it whenever `version` changes.
struct SkeletonDefinition {
  std::string subject;
  std::uint64_t version = 0;           ///< content hash, see skeleton_version()
  std::string solver;
  std::vector<std::string> joint_names;
  std::vector<std::int16_t> parents;   ///< -1 for the root
  std::vector<Vec3f> rest_offsets;     ///< joint origin in the parent joint frame at rest, length_unit
  std::string length_unit = "mm";
  std::string up_axis = "Z";
  std::string handedness = "right";
  std::string profile = "raw";
};

/// A stable 64-bit hash (FNV-1a) of every field but `version` itself.
std::uint64_t skeleton_version(const SkeletonDefinition& definition);

}  // namespace usolver
