#pragma once
// Where markers sit on the body: each marker rigidly attached to one joint of the solved skeleton.
#include <string>
#include <vector>

#include "usolver/motion/rotation.hpp"

namespace usolver::motion {

struct MarkerPlacement {
  std::string name;
  std::string joint;                ///< a joint of the solved skeleton profile
  Vec3 offset_mm = Vec3::Zero();    ///< p_JM: marker in the joint's rest-aligned frame, mm
  /// Standard deviation of this placement between actors, per axis of the joint's rest-aligned
  /// frame, mm: the layout model's spread (docs/data.md), and the calibration's prior.
  Vec3 sigma_mm = Vec3::Constant(10);
  std::string group;                ///< markers that move together between actors (a head band); "" = none
  double residual_mm = -1;          ///< RMS fit residual from calibration; -1 = not calibrated
};

/// Markers whose placements vary together between actors: per axis, the share of a member's
/// variance that is common to the group (0: independent, 1: the group moves as one). With
/// mirror_y, a right-side member (R..., with an L... twin) takes the common draw mirrored in Y,
/// so a wider belt moves both waist markers outwards.
struct MarkerGroup {
  std::string name;
  Vec3 shared = Vec3::Zero();
  bool mirror_y = false;
};

struct MarkerLayout {
  std::string name;
  std::string skeleton;             ///< the skeleton profile it attaches to
  std::string calibration;          ///< how the offsets were obtained (command, data)
  std::vector<MarkerPlacement> markers;
  std::vector<MarkerGroup> groups;

  int size() const { return static_cast<int>(markers.size()); }
  std::vector<std::string> names() const;
  const MarkerGroup* group(const std::string& name) const;  ///< nullptr when there is none
};

/// Loads / saves a layout JSON (see solver/profiles/cmu41_layout.json); load throws BadInputError
/// naming the file and the bad entry.
MarkerLayout load_marker_layout(const std::string& path);
void save_marker_layout(const MarkerLayout& layout, const std::string& path);
std::string default_marker_layout_path();  ///< solver/profiles/cmu41_layout.json

/// A layout resolved against a skeleton profile, for the hot loops: marker m rides profile joint
/// joint[m] at offset[m]. p_WM = p_WJ + R_WJ * offset.
struct BoundLayout {
  std::vector<int> joint;
  std::vector<Vec3> offset_mm;
  int size() const { return static_cast<int>(joint.size()); }
};
/// Throws BadInputError naming a marker whose joint is not in `profile_joints`.
BoundLayout bind_layout(const MarkerLayout& layout, const std::vector<std::string>& profile_joints);
/// The offsets p_JM as markers * 3 floats (mm), as mpmpe_mm takes them.
std::vector<float> flat_offsets_mm(const BoundLayout& layout);

}  // namespace usolver::motion
