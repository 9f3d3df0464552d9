#pragma once
// A take of skeletal motion: per-frame root position and local joint rotations.
#include <string>
#include <vector>

#include "usolver/motion/skeleton.hpp"

namespace usolver::motion {

struct MotionClip {
  std::string name;
  double rate_hz = 120.0;
  int first_frame = 1;              ///< the source's number for frame 0 (AMC frames count from 1)
  std::vector<Vec3> root_mm;        ///< p_W_root per frame, mm
  std::vector<Quat> local;          ///< frame * joints + joint, rest-aligned local rotations

  int frame_count() const { return static_cast<int>(root_mm.size()); }
  const Quat* frame_local(int frame, int joints) const { return local.data() + static_cast<std::size_t>(frame) * joints; }
};

/// A skeleton with its motion, both in the world frame.
struct Take {
  Skeleton skeleton;
  MotionClip motion;
};

}  // namespace usolver::motion
