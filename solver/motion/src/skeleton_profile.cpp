#include "usolver/motion/skeleton_profile.hpp"
#include "usolver/core/data_dir.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "usolver/core/errors.hpp"

namespace usolver::motion {

void SkeletonProfile::bind(const Skeleton& skeleton) {
  source.clear();
  parents.clear();
  for (const auto& j : joints) {
    const int s = skeleton.find(j);
    if (s < 0) throw BadInputError("skeleton profile " + name + ": the motion skeleton has no joint '" + j + "'");
    source.push_back(s);
  }
  if (source.empty() || source[0] != 0)
    throw BadInputError("skeleton profile " + name + ": expected the skeleton's root first, got '" +
                        (joints.empty() ? std::string("nothing") : joints[0]) + "'");
  for (int k = 0; k < size(); ++k) {
    int parent = -1;
    for (int a = skeleton.parents[source[k]]; a >= 0 && parent < 0; a = skeleton.parents[a])
      for (int q = 0; q < k; ++q)
        if (source[q] == a) parent = q;
    if (k > 0 && parent < 0)
      throw BadInputError("skeleton profile " + name + ": joint '" + joints[k] + "' comes before its ancestors");
    parents.push_back(parent);
  }
}

SkeletonProfile load_skeleton_profile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInputError(path + ": cannot open the skeleton profile");
  SkeletonProfile p;
  try {
    const auto j = nlohmann::json::parse(in);
    p.name = j.at("name").get<std::string>();
    p.joints = j.at("joints").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(path + ": expected a skeleton profile with 'name' and 'joints': " + e.what());
  }
  if (p.joints.empty()) throw BadInputError(path + ": expected at least one joint");
  return p;
}

std::string default_skeleton_profile_path() { return data_path("profiles/cmu_skeleton.json"); }

}  // namespace usolver::motion
