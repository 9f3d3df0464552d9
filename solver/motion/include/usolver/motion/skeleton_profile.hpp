#pragma once
// The solved skeleton: the subset of a motion skeleton's joints that the solver outputs.
#include <string>
#include <vector>

#include "usolver/motion/skeleton.hpp"

namespace usolver::motion {

struct SkeletonProfile {
  std::string name;
  std::vector<std::string> joints;  ///< output order; joints[0] is the root
  std::vector<int> parents;         ///< nearest kept ancestor, -1 for the root; filled by bind()
  std::vector<int> source;          ///< index of each joint in the bound motion skeleton

  int size() const { return static_cast<int>(joints.size()); }
  /// Resolves joints against a motion skeleton; throws BadInputError naming a joint the skeleton
  /// lacks or a root that is not the skeleton's root.
  void bind(const Skeleton& skeleton);
};

/// Loads a profile (see solver/profiles/cmu_skeleton.json); throws BadInputError naming the file.
SkeletonProfile load_skeleton_profile(const std::string& path);
std::string default_skeleton_profile_path();  ///< solver/profiles/cmu_skeleton.json

}  // namespace usolver::motion
