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
  double sigma_mm = 10;             ///< spread of this placement between subjects (randomisation)
  double slide_mm = 0;              ///< extra +-range along the segment (thigh, shank, arm markers)
  double residual_mm = -1;          ///< RMS fit residual from calibration; -1 = not calibrated
};

struct MarkerLayout {
  std::string name;
  std::string skeleton;             ///< the skeleton profile it attaches to
  std::string calibration;          ///< how the offsets were obtained (command, data)
  std::vector<MarkerPlacement> markers;

  int size() const { return static_cast<int>(markers.size()); }
  std::vector<std::string> names() const;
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
