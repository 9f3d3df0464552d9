#include "usolver/fit/kinematic_body.hpp"

#include "usolver/core/errors.hpp"

namespace usolver::fit {

KinematicBody template_body(const std::vector<std::string>& joints, const std::vector<int>& parents,
                            const std::vector<float>& rest_offsets_mm, const motion::MarkerLayout& layout) {
  const int J = static_cast<int>(joints.size());
  if (J == 0 || static_cast<int>(parents.size()) != J || static_cast<int>(rest_offsets_mm.size()) != 3 * J)
    throw BadInputError("kinematic body: " + std::to_string(J) + " joints need as many parents and " +
                        std::to_string(3 * J) + " rest offsets (got " + std::to_string(parents.size()) + " and " +
                        std::to_string(rest_offsets_mm.size()) + ")");
  KinematicBody b;
  b.parents = parents;
  for (int j = 0; j < J; ++j) {
    if (parents[j] >= j || (j == 0) != (parents[j] < 0))
      throw BadInputError("kinematic body: joint " + joints[j] + " has parent " + std::to_string(parents[j]) +
                          "; the root must come first and every parent before its children");
    b.bone_mm.emplace_back(j == 0 ? Vec3::Zero() : Vec3(rest_offsets_mm[3 * j], rest_offsets_mm[3 * j + 1], rest_offsets_mm[3 * j + 2]));
  }
  const motion::BoundLayout bound = motion::bind_layout(layout, joints);
  b.marker_joint = bound.joint;
  b.marker_mm = bound.offset_mm;
  for (const auto& m : layout.markers) b.marker_sigma_mm.push_back(m.sigma_mm);
  return b;
}

std::vector<float> flattened(const std::vector<Vec3>& v) {
  std::vector<float> out;
  out.reserve(v.size() * 3);
  for (const auto& x : v) out.insert(out.end(), {static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z())});
  return out;
}

std::vector<Vec3> unflattened(const std::vector<float>& xyz) {
  std::vector<Vec3> out;
  out.reserve(xyz.size() / 3);
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) out.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  return out;
}

network::ActorOffsets actor_offsets(const KinematicBody& body) { return {flattened(body.marker_mm), flattened(body.bone_mm)}; }

}  // namespace usolver::fit
