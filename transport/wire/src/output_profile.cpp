#include "usolver/wire/output_profile.hpp"

#include <string>

#include "usolver/core/errors.hpp"

namespace usolver {
namespace {

constexpr ProfileAxes raw_axes{{0, 1, 2}, {1.f, 1.f, 1.f}, 1.f, "mm", "Z", "right"};
constexpr ProfileAxes unreal_axes{{0, 1, 2}, {1.f, -1.f, 1.f}, 0.1f, "cm", "Z", "left"};
constexpr ProfileAxes unity_axes{{1, 2, 0}, {-1.f, 1.f, 1.f}, 0.001f, "m", "Y", "left"};

float component(Vec3f v, int i) noexcept { return i == 0 ? v.x : i == 1 ? v.y : v.z; }

// M v without the scale.
Vec3f permute(const ProfileAxes& a, Vec3f v) noexcept {
  return {a.sign[0] * component(v, a.axis[0]), a.sign[1] * component(v, a.axis[1]),
          a.sign[2] * component(v, a.axis[2])};
}

// det M of a signed permutation: the signs' product times the permutation's parity.
float determinant(const ProfileAxes& a) noexcept {
  int inversions = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) inversions += a.axis[i] > a.axis[j];
  return a.sign[0] * a.sign[1] * a.sign[2] * (inversions % 2 ? -1.f : 1.f);
}

}  // namespace

std::optional<OutputProfile> parse_output_profile(std::string_view name) noexcept {
  if (name == "raw") return OutputProfile::raw;
  if (name == "unreal") return OutputProfile::unreal;
  if (name == "unity") return OutputProfile::unity;
  return std::nullopt;
}

std::string_view to_string(OutputProfile profile) noexcept {
  switch (profile) {
    case OutputProfile::unreal: return "unreal";
    case OutputProfile::unity: return "unity";
    case OutputProfile::raw: break;
  }
  return "raw";
}

const ProfileAxes& axes_of(OutputProfile profile) noexcept {
  switch (profile) {
    case OutputProfile::unreal: return unreal_axes;
    case OutputProfile::unity: return unity_axes;
    case OutputProfile::raw: break;
  }
  return raw_axes;
}

Vec3f to_profile(const ProfileAxes& axes, Vec3f p_mm) noexcept {
  const auto p = permute(axes, p_mm);
  return {p.x * axes.scale, p.y * axes.scale, p.z * axes.scale};
}

Quatf to_profile(const ProfileAxes& axes, Quatf q) noexcept {
  const float det = determinant(axes);
  const auto v = permute(axes, {q.x, q.y, q.z});
  return {q.w, det * v.x, det * v.y, det * v.z};
}

std::vector<int> parent_first_order(const std::vector<std::int16_t>& parents) {
  const int n = static_cast<int>(parents.size());
  std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
  std::vector<int> stack;
  for (int j = n - 1; j >= 0; --j) {
    const int p = parents[static_cast<std::size_t>(j)];
    if (p < 0 || p >= n) stack.push_back(j);  // a root (roots in their original order)
    else children[static_cast<std::size_t>(p)].push_back(j);
  }
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(n));
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    const auto& c = children[static_cast<std::size_t>(j)];
    for (auto it = c.begin(); it != c.end(); ++it) stack.push_back(*it);  // c holds children in reverse
  }
  if (static_cast<int>(order.size()) != n)
    throw BadInputError("skeleton hierarchy has a cycle: " + std::to_string(n - static_cast<int>(order.size())) +
                        " joints are not reachable from a root");
  return order;
}

ProfileConverter::ProfileConverter(OutputProfile profile, const SkeletonDefinition& raw)
    : profile_(profile), skeleton_(raw) {
  const auto& axes = axes_of(profile);
  const auto n = raw.joint_names.size();
  source_of_.resize(n);
  if (profile == OutputProfile::unreal) {
    source_of_ = parent_first_order(raw.parents);
  } else {
    for (std::size_t j = 0; j < n; ++j) source_of_[j] = static_cast<int>(j);
  }
  std::vector<std::int16_t> new_index(n, -1);
  for (std::size_t j = 0; j < n; ++j) new_index[static_cast<std::size_t>(source_of_[j])] = static_cast<std::int16_t>(j);
  for (std::size_t j = 0; j < n; ++j) {
    const auto src = static_cast<std::size_t>(source_of_[j]);
    skeleton_.joint_names[j] = raw.joint_names[src];
    const int p = raw.parents[src];
    skeleton_.parents[j] = p < 0 ? std::int16_t{-1} : new_index[static_cast<std::size_t>(p)];
    if (src < raw.rest_offsets.size()) skeleton_.rest_offsets[j] = to_profile(axes, raw.rest_offsets[src]);
  }
  skeleton_.length_unit = axes.length_unit;
  skeleton_.up_axis = axes.up_axis;
  skeleton_.handedness = axes.handedness;
  skeleton_.profile = to_string(profile);
}

void ProfileConverter::convert(PoseFrame& pose) {
  const auto& axes = axes_of(profile_);
  scratch_.resize(pose.joints.size());
  for (std::size_t j = 0; j < pose.joints.size(); ++j) {
    const auto src = j < source_of_.size() ? static_cast<std::size_t>(source_of_[j]) : j;
    const auto& in = pose.joints[src];
    scratch_[j] = {to_profile(axes, in.local_rotation), to_profile(axes, in.local_translation),
                   to_profile(axes, in.global_rotation), to_profile(axes, in.global_translation)};
  }
  pose.joints.swap(scratch_);
  if (pose.confidence.size() == source_of_.size()) {
    scratch_confidence_.resize(pose.confidence.size());
    for (std::size_t j = 0; j < source_of_.size(); ++j)
      scratch_confidence_[j] = pose.confidence[static_cast<std::size_t>(source_of_[j])];
    pose.confidence.swap(scratch_confidence_);
  }
}

}  // namespace usolver
