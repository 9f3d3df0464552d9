#pragma once
// The classical solver's model of one subject: a rigid-segment skeleton and where each marker
// sits on it. Positions in mm; every frame is rest-aligned (world axes in the rest pose).
#include <string>
#include <vector>

#include "usolver/motion/marker_layout.hpp"
#include "usolver/network/actor_input.hpp"

namespace usolver::fit {

using motion::Mat3;
using motion::Vec3;

struct KinematicBody {
  std::vector<int> parents;        ///< per joint, parents[j] < j, -1 for the root (joint 0)
  std::vector<Vec3> bone_mm;       ///< b_j: joint j's rest position relative to its parent (root: 0)
  std::vector<int> marker_joint;   ///< the joint marker m rides
  std::vector<Vec3> marker_mm;     ///< o_m: marker m in its joint's frame
  std::vector<Vec3> marker_sigma_mm;  ///< per axis of o_m: how far it may sit from the template between actors

  int joints() const { return static_cast<int>(parents.size()); }
  int markers() const { return static_cast<int>(marker_joint.size()); }
};

/// x, y, z of each vector as floats (a body's offsets as an actor model takes them, in mm).
std::vector<float> flattened(const std::vector<Vec3>& v);
/// Each three floats as a vector: flattened's inverse (a trailing partial triple is left out).
std::vector<Vec3> unflattened(const std::vector<float>& xyz);

/// A body as an actor model's input: its marker offsets (mm, in each joint's frame) and bone
/// offsets (mm, in each parent's frame), flattened.
network::ActorOffsets actor_offsets(const KinematicBody& body);

/// The template body: a reference skeleton (`rest_offsets_mm`, J * 3, parent frame) and a layout
/// whose markers ride `joints`. Throws BadInputError naming what does not fit together.
KinematicBody template_body(const std::vector<std::string>& joints, const std::vector<int>& parents,
                            const std::vector<float>& rest_offsets_mm, const motion::MarkerLayout& layout);

}  // namespace usolver::fit
