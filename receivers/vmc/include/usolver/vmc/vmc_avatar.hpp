#pragma once
// The VMC protocol's view of a usolver skeleton: which joint drives which Unity HumanBodyBones
// bone, and one OSC bundle per pose (/VMC/Ext/OK, /VMC/Ext/T, /VMC/Ext/Root/Pos, /VMC/Ext/Bone/Pos
// per bone) in Unity's frame: metres, Y up, left-handed, quaternions x y z w. docs/receivers.md.
#include <string>
#include <vector>

#include "usolver/vmc/osc_bundle.hpp"
#include "usolver/wire/output_profile.hpp"
#include "usolver/wire/pose_frame.hpp"
#include "usolver/wire/skeleton_definition.hpp"

namespace usolver {

struct VmcBone {
  std::string name;  ///< Unity HumanBodyBones name ("Hips", "LeftUpperArm", ...)
  int joint = -1;    ///< the skeleton's joint whose frame the bone is
  int parent = -1;   ///< the bone above it in this list; -1 for Hips (its parent is the root)
};

/// The HumanBodyBones name a joint of the shipped (CMU ASF) skeleton drives, or "" for none:
/// root Hips, lowerback Spine, upperback Chest, thorax UpperChest, lowerneck Neck, head Head,
/// l/rclavicle Shoulder, l/rhumerus UpperArm, l/rradius LowerArm, l/rwrist Hand, l/rfemur UpperLeg,
/// l/rtibia LowerLeg, l/rfoot Foot, l/rtoes Toes. Joints with none (upperneck, hand) fold into the
/// bones above them.
std::string vmc_bone_name(const std::string& joint);

class VmcAvatar {
 public:
  /// A skeleton in the raw or unity profile (the unreal one's joint order and axes are another
  /// engine's; throws BadInputError saying so), with a joint that drives Hips.
  explicit VmcAvatar(const SkeletonDefinition& skeleton);
  const std::vector<VmcBone>& bones() const noexcept { return bones_; }
  std::uint64_t skeleton_version() const noexcept { return version_; }

  /// The bundle of one pose of this skeleton: Root/Pos "root" at the origin with no rotation,
  /// then every bone's local position (in its parent bone's frame, m) and local rotation
  /// (parent bone frame <- bone frame), so the chain from the root composes to the pose's
  /// global transforms in Unity's frame. `time_s` goes into /VMC/Ext/T.
  const std::vector<std::uint8_t>& bundle(const PoseFrame& pose, float time_s);

 private:
  std::vector<VmcBone> bones_;
  std::uint64_t version_ = 0;
  bool convert_ = false;  // raw poses: to Unity's frame here
  OscBundle osc_;
  std::vector<Vec3f> p_;
  std::vector<Quatf> q_;
};

}  // namespace usolver
