#include "usolver/vmc/vmc_avatar.hpp"

#include <map>

#include "usolver/core/errors.hpp"

namespace usolver {

namespace {

Quatf conj(Quatf q) { return {q.w, -q.x, -q.y, -q.z}; }
Quatf mul(Quatf a, Quatf b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
Vec3f rotate(Quatf q, Vec3f v) {
  const Quatf r = mul(mul(q, {0, v.x, v.y, v.z}), conj(q));
  return {r.x, r.y, r.z};
}

const std::map<std::string, std::string>& names() {
  static const std::map<std::string, std::string> m{
      {"root", "Hips"}, {"lowerback", "Spine"}, {"upperback", "Chest"}, {"thorax", "UpperChest"}, {"lowerneck", "Neck"},
      {"head", "Head"}, {"lclavicle", "LeftShoulder"}, {"lhumerus", "LeftUpperArm"}, {"lradius", "LeftLowerArm"},
      {"lwrist", "LeftHand"}, {"rclavicle", "RightShoulder"}, {"rhumerus", "RightUpperArm"}, {"rradius", "RightLowerArm"},
      {"rwrist", "RightHand"}, {"lfemur", "LeftUpperLeg"}, {"ltibia", "LeftLowerLeg"}, {"lfoot", "LeftFoot"},
      {"ltoes", "LeftToes"}, {"rfemur", "RightUpperLeg"}, {"rtibia", "RightLowerLeg"}, {"rfoot", "RightFoot"},
      {"rtoes", "RightToes"}};
  return m;
}

}  // namespace

std::string vmc_bone_name(const std::string& joint) {
  const auto it = names().find(joint);
  return it == names().end() ? std::string() : it->second;
}

VmcAvatar::VmcAvatar(const SkeletonDefinition& s) : version_(s.version) {
  if (s.profile != "raw" && s.profile != "unity")
    throw BadInputError("usolver-vmc: subject '" + s.subject + "' is published in the " + s.profile +
                        " profile; VMC needs raw or unity (usolver-live --output-profile raw or unity)");
  convert_ = s.profile == "raw";
  std::vector<int> bone_of(s.joint_names.size(), -1);  // joint -> its bone, or the bone it folds into
  for (std::size_t j = 0; j < s.joint_names.size(); ++j) {
    const int parent = s.parents[j];
    const int above = parent >= 0 && parent < static_cast<int>(j) ? bone_of[static_cast<std::size_t>(parent)] : -1;
    const auto name = vmc_bone_name(s.joint_names[j]);
    if (name.empty()) {
      bone_of[j] = above;
      continue;
    }
    bone_of[j] = static_cast<int>(bones_.size());
    bones_.push_back({name, static_cast<int>(j), above});
  }
  if (bones_.empty() || bones_.front().name != "Hips")
    throw BadInputError("usolver-vmc: subject '" + s.subject + "' has no joint that drives Hips (its first joint must be 'root')");
}

const std::vector<std::uint8_t>& VmcAvatar::bundle(const PoseFrame& pose, float time_s) {
  static const ProfileAxes& unity = axes_of(OutputProfile::unity);
  p_.resize(bones_.size());
  q_.resize(bones_.size());
  for (std::size_t b = 0; b < bones_.size(); ++b) {
    const auto& j = pose.joints.at(static_cast<std::size_t>(bones_[b].joint));
    const Vec3f p_mm = j.global_translation;
    p_[b] = convert_ ? to_profile(unity, p_mm) : p_mm;
    q_[b] = convert_ ? to_profile(unity, j.global_rotation) : j.global_rotation;
  }
  osc_.clear();
  osc_.message("/VMC/Ext/OK", "i").add(std::int32_t{1});
  osc_.message("/VMC/Ext/T", "f").add(time_s);
  osc_.message("/VMC/Ext/Root/Pos", "sfffffff").add("root").add(0.f).add(0.f).add(0.f).add(0.f).add(0.f).add(0.f).add(1.f);
  for (std::size_t b = 0; b < bones_.size(); ++b) {
    const int parent = bones_[b].parent;
    Vec3f p = p_[b];
    Quatf q = q_[b];
    if (parent >= 0) {  // in the parent bone's frame
      const Quatf qp = conj(q_[static_cast<std::size_t>(parent)]);
      const Vec3f& pp = p_[static_cast<std::size_t>(parent)];
      p = rotate(qp, {p.x - pp.x, p.y - pp.y, p.z - pp.z});
      q = mul(qp, q);
    }
    osc_.message("/VMC/Ext/Bone/Pos", "sfffffff").add(bones_[b].name).add(p.x).add(p.y).add(p.z).add(q.x).add(q.y).add(q.z).add(q.w);
  }
  return osc_.bytes();
}

}  // namespace usolver
