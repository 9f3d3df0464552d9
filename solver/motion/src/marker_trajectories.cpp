#include "usolver/motion/marker_trajectories.hpp"

#include <cstring>

#include "usolver/core/marker_label.hpp"

namespace usolver::motion {

int MarkerTrajectories::find(const std::string& label) const {
  const std::string want = canonical_marker_label(label);
  for (int i = 0; i < marker_count(); ++i)
    if (canonical_marker_label(labels[i]) == want) return i;
  return -1;
}

MarkerTrajectories to_model_slots(const MarkerTrajectories& capture,
                                          const std::vector<std::string>& slots, std::vector<std::string>* missing) {
  MarkerTrajectories out;
  out.labels = slots;
  out.frame_count = capture.frame_count;
  const int M = static_cast<int>(slots.size());
  out.positions_mm.assign(static_cast<std::size_t>(capture.frame_count) * M * 3, 0.f);
  out.valid.assign(static_cast<std::size_t>(capture.frame_count) * M, 0);
  for (int m = 0; m < M; ++m) {
    const int c = capture.find(slots[m]);
    if (c < 0) {
      if (missing) missing->push_back(slots[m]);
      continue;
    }
    for (int t = 0; t < capture.frame_count; ++t) {
      const std::size_t from = static_cast<std::size_t>(t) * capture.marker_count() + c;
      const std::size_t to = static_cast<std::size_t>(t) * M + m;
      out.valid[to] = capture.valid[from];
      if (capture.valid[from]) std::memcpy(&out.positions_mm[to * 3], &capture.positions_mm[from * 3], 3 * sizeof(float));
    }
  }
  return out;
}

}  // namespace usolver::motion
