#pragma once
// Per-frame centring of the streaming (causal) models, shared by the trainer, the window solve and
// the streaming solver so that all three feed the network the same numbers.
#include <cstdint>

namespace usolver::network {

/// Scale of the anchor step fed to a causal network: mm per frame -> cm per frame (a walk at
/// 120 Hz steps about 1.2), so it sits in the same range as the other inputs.
inline constexpr float kAnchorStepScale = 0.1f;

/// Follows a stream's anchor: the mean of each frame's observed markers p_WM (mm, world frame W).
/// A frame without observed markers keeps the previous anchor. The step is the anchor's move from
/// the previous frame when both frames had markers, else zero (a reappearing subject is no jump).
class AnchorTracker {
 public:
  /// positions_mm: markers * 3; observed: markers (0 = missing, its position ignored).
  void next(const float* positions_mm, const std::uint8_t* observed, int markers);
  void reset() { *this = AnchorTracker(); }
  const float* anchor_mm() const { return anchor_; }
  const float* step_mm() const { return step_; }

 private:
  float anchor_[3] = {0, 0, 0}, step_[3] = {0, 0, 0};
  bool previous_had_markers_ = false;
};

inline void AnchorTracker::next(const float* positions_mm, const std::uint8_t* observed, int markers) {
  double sum[3] = {0, 0, 0};
  int count = 0;
  for (int m = 0; m < markers; ++m)
    if (observed[m]) {
      for (int a = 0; a < 3; ++a) sum[a] += positions_mm[3 * m + a];
      ++count;
    }
  for (int a = 0; a < 3; ++a) {
    const float now = count ? static_cast<float>(sum[a] / count) : anchor_[a];
    step_[a] = count && previous_had_markers_ ? now - anchor_[a] : 0.f;
    anchor_[a] = now;
  }
  previous_had_markers_ = count > 0;
}

}  // namespace usolver::network
