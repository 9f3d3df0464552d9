#pragma once
// Acclaim skeleton (ASF) and motion (AMC) files, as written by Vicon BodyBuilder for CMU and HDM05.
#include <string>
#include <vector>

#include "usolver/motion/motion_clip.hpp"
#include "usolver/motion/world_frame.hpp"

namespace usolver::motion {

struct AsfBone {
  std::string name;
  Vec3 direction;                 ///< unit vector, ASF axes, rest pose
  double length = 0;              ///< ASF length units
  Vec3 axis_deg = Vec3::Zero();   ///< the bone frame C, as Euler angles (degrees)
  std::string axis_order = "XYZ"; ///< "XYZ" = rotate about X first
  std::vector<char> dofs;         ///< 'x','y','z' in the order the AMC lists them
  std::string parent;             ///< "root" or another bone
};

struct AsfSkeleton {
  std::string path;
  double length_unit = 1.0;       ///< :units length (0.45 for CMU: 1 unit = 25.4 / 0.45 mm)
  bool degrees = true;
  std::vector<std::string> root_order;  ///< e.g. TX TY TZ RX RY RZ
  std::string root_axis_order = "XYZ";
  Vec3 root_position = Vec3::Zero();
  Vec3 root_orientation_deg = Vec3::Zero();
  std::vector<AsfBone> bones;     ///< parents before children
};

/// Reads an ASF; throws BadInputError naming the file, line and what is wrong.
AsfSkeleton read_asf(const std::string& path);

/// The skeleton in the world frame: joint 0 "root", then one joint per bone (parents first).
Skeleton to_world_skeleton(const AsfSkeleton& asf);

/// Reads an AMC against its ASF (the manifest's pairing) into the world frame of asf_to_c3d.
/// Throws BadInputError for a value count that does not match the bone's dofs, an unknown bone,
/// or a non-numeric value, naming file and line.
Take read_amc(const AsfSkeleton& asf, const std::string& path, double rate_hz = 120.0);

}  // namespace usolver::motion
