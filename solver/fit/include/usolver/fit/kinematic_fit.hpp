#pragma once
// The optimisation-based solver (the MoSh++ / commercial-solver family): per frame,
// Levenberg-Marquardt over the root position and every joint's rotation, minimising a robust
// (Geman-McClure) distance between the body's predicted and the observed markers, missing markers left
// out, warm-started from the previous frame.
#include <Eigen/Cholesky>
#include <cstdint>
#include <vector>

#include "usolver/fit/detail/body_pose.hpp"
#include "usolver/fit/kinematic_body.hpp"

namespace usolver::fit {

struct FitOptions {
  double robust_mm = 30;       ///< robust scale: a marker this far off weighs a quarter, 10x as far 1e-4
  int iterations = 10;         ///< LM iterations per tracked frame
  int start_iterations = 60;   ///< on the first frame (or after losing track), from the rest pose
  double hold = 1e2;           ///< mm^2 per rad^2 pulling each joint to its last rotation (unseen joints hold)
  int min_markers = 4;         ///< fewer observed markers: the frame keeps the previous pose
};

/// refine_pose's settings: a few iterations from another solver's pose, each joint held to it.
struct RefineOptions {
  int iterations = 4;
  /// mm^2 per rad^2 to the given rotation: 0.1 rad costs what a 5.5 mm marker residual does. 3e3 of
  /// 0, 1e3, 3e3, 1e4 and 1e5 (docs/calibration.md, "The default solve"): within 1 mm of the best
  /// positions on every take, and the best rotations on synthetic actors.
  double hold = 3e3;
};

/// Fits one frame after another. Holds the pose and a preallocated workspace; no allocation per frame.
class KinematicFitter {
 public:
  KinematicFitter(KinematicBody body, FitOptions options = {});

  /// Fits the frame: xyz (markers * 3, mm, world) where observed (markers; a non-finite position
  /// counts as unobserved) and writes y (joints * 9, the window Y layout: 6D of R_WJ, p_WJ mm).
  /// Returns false when too few markers were seen; y then holds the previous pose.
  bool fit(const float* xyz_mm, const std::uint8_t* observed, float* y);
  /// Marker consistency for another solver's pose y (joints * 9, the window Y layout, e.g. the
  /// network's): starting from its rotations and root, a few robust LM iterations move the
  /// body (this fitter's bones and markers) onto the observed markers while each joint is held
  /// to y's rotation, so what the markers do not show (a twist) stays as given. y is
  /// overwritten with the refined pose (positions from the body's bones); false, y untouched,
  /// when too few markers were seen. The fitter's tracking state is not used or changed.
  bool refine(const float* xyz_mm, const std::uint8_t* observed, float* y, const RefineOptions& options = {});
  /// Forget the pose: the next frame starts from the rest pose aligned to its markers.
  void reset() { tracking_ = false; }

  const KinematicBody& body() const { return body_; }
  const std::vector<Mat3>& rotations() const { return pose_.R; }  ///< R_WJ of the last fit
  const std::vector<Vec3>& positions() const { return pose_.p; }  ///< p_WJ of the last fit, mm
  double last_rms_mm() const { return rms_mm_; }             ///< RMS of the inlier residuals
  const detail::BodyPose& pose() const { return pose_; }

 private:
  void start(const float* xyz);
  Vec3 drift(int joint) const;
  double cost(const float* xyz, double c) const;
  void step(const float* xyz, double c, double lambda);
  void solve(const float* xyz, int iterations, bool anneal);
  int see(const float* xyz_mm, const std::uint8_t* observed);

  KinematicBody body_;
  FitOptions options_;
  std::vector<std::vector<int>> chain_;  // per joint: itself and its ancestors
  bool tracking_ = false;
  detail::BodyPose pose_, saved_, tracked_;  // tracked_: the fit's own pose while refine() runs
  std::vector<Mat3> held_;  // the local rotations the frame started from
  Eigen::MatrixXd H_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  Eigen::VectorXd g_, delta_;
  std::vector<std::uint8_t> seen_;
  double hold_ = 0;
  double rms_mm_ = 0;
};

/// refine() over a whole take: y (frames * J * 9) in place.
void refine_take(const KinematicBody& body, const float* xyz_mm, const std::uint8_t* observed, int frames, float* y,
                 const RefineOptions& options = {});

/// Solves a whole take (markers in the body's slot order): calibrates the body on its first
/// `calibration_s` seconds (calibrate_body; 0: the template as it is), then fits every frame in
/// order. frames * J * 9.
std::vector<float> fit_take(const KinematicBody& template_body, const float* xyz_mm, const std::uint8_t* observed,
                            int frames, double rate_hz, double calibration_s = 2.0, FitOptions options = {});

}  // namespace usolver::fit
