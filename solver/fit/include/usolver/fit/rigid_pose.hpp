#pragma once
// One rigid skeleton out: another solver's joints (a network's free points, whose bone lengths
// change from frame to frame) made forward kinematics of rotations on the subject's bones, so the
// positions a receiver is sent are the ones the rotations it is sent reproduce.
#include <cstdint>
#include <vector>

#include "usolver/fit/kinematic_fit.hpp"

namespace usolver::fit {

struct RigidOptions {
  int iterations = 4;       ///< Levenberg-Marquardt iterations from the given pose
  double hold = 1e4;        ///< mm^2 per rad^2 to the given rotations: 0.1 rad weighs what a 10 mm joint miss does
                            ///< (docs/network.md: on the real takes 1e4 beats 1e2..1e5 and the free joints)
  double robust_mm = 100;   ///< robust scale of a joint's miss (a wild joint pulls less)
};

/// Fits the bones to one frame's joints after another. Holds a preallocated workspace; no
/// allocation per frame.
class RigidPoseFitter {
 public:
  /// parents: per joint, parents[j] < j, -1 for the root; bones_mm: b_j, joint j's rest position
  /// in its parent's frame (mm; the root's is ignored).
  RigidPoseFitter(const std::vector<int>& parents, const std::vector<Vec3>& bones_mm, RigidOptions options = {});

  /// y: one frame, joints * 9 (the window Y layout: 6D of R_WJ, p_WJ mm, world), rewritten in
  /// place as the rigid pose nearest it: root and rotations by a robust fit of the bones' joint
  /// positions to y's while each joint is held to y's rotation (so a twist no joint shows stays
  /// y's), positions then forward kinematics of those rotations on the bones. Non-finite joint
  /// positions are left out of the fit; with fewer than 4 finite joints y is left as it is and
  /// false returned.
  bool fit(float* y);

  const KinematicBody& body() const { return fitter_.body(); }  ///< the bones (markers: the joints)

 private:
  KinematicFitter fitter_;
  RigidOptions options_;
  std::vector<float> targets_;        // joints * 3, mm
  std::vector<std::uint8_t> finite_;  // joints
};

/// fit() on every frame of y (frames * joints * 9) in place.
void rigid_take(const std::vector<int>& parents, const std::vector<Vec3>& bones_mm, int frames, float* y, RigidOptions options = {});

/// The largest standard deviation over frames of any bone's length |p_j - p_parent| in y
/// (frames * joints * 9), mm; and, in *mean_sd_mm when given, the mean over bones. 0 for a
/// rigid pose.
double bone_length_sd_mm(const float* y, int frames, const std::vector<int>& parents, double* mean_sd_mm = nullptr);

}  // namespace usolver::fit
