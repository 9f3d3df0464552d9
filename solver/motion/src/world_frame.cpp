#include "usolver/motion/world_frame.hpp"

namespace usolver::motion {

WorldFrame asf_to_c3d(double asf_length_unit) {
  WorldFrame f;
  f.A << 0, 0, 1,
         1, 0, 0,
         0, 1, 0;
  f.mm_per_unit = 25.4 / asf_length_unit;
  return f;
}

}  // namespace usolver::motion
