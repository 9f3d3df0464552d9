#include "usolver/motion/skeleton_file.hpp"

#include <filesystem>

#include "usolver/core/errors.hpp"
#include "usolver/motion/asf_amc.hpp"
#include "usolver/motion/bvh.hpp"
#include "usolver/motion/motion_library.hpp"
#include "usolver/motion/world_frame.hpp"

namespace usolver::motion {

Skeleton read_skeleton_file(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".asf" || ext == ".ASF") return to_world_skeleton(read_asf(path));
  if (ext == ".bvh" || ext == ".BVH") return read_bvh(path, WorldFrame{asf_to_c3d(1.0).A, 10.0}).skeleton;  // cm, ASF axes
  throw BadInputError(path + ": expected a skeleton file ending in .asf or .bvh, got '" + ext + "'");
}

std::vector<Vec3> profile_bones_of_file(const std::string& path, SkeletonProfile profile) {
  const Skeleton s = read_skeleton_file(path);
  try {
    profile.bind(s);
  } catch (const BadInputError& e) {
    throw BadInputError(path + ": " + e.what());
  }
  return profile_rest_offsets(s, profile);
}

}  // namespace usolver::motion
