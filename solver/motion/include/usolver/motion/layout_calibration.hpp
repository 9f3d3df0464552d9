#pragma once
// Fits marker offsets to a real capture given its skeletal solve (least squares over all frames).
#include <string>
#include <vector>

#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/marker_trajectories.hpp"
#include "usolver/motion/motion_clip.hpp"
#include "usolver/motion/skeleton_profile.hpp"

namespace usolver::motion {

struct MarkerFit {
  std::string marker, joint;
  Vec3 offset_mm = Vec3::Zero();  ///< p_JM minimising sum |R_WJ p_JM + p_WJ - p_WM|^2
  double rms_mm = 0;              ///< residual over the frames the marker was seen
  int frames = 0;
  std::string best_joint;         ///< the profile joint that would fit it best, and its residual
  double best_rms_mm = 0;
};

/// The FK root against the centroid of the four waist markers (LFWT RFWT LBWT RBWT): how well the
/// motion's world frame and timing match the capture.
struct RootCheck {
  int frames = 0;
  double mean_distance_mm = 0;      ///< |p_W_root - centroid|, raw
  Vec3 offset_in_root_mm = Vec3::Zero();  ///< the centroid in the root frame, fitted
  double rigid_rms_mm = 0;          ///< residual once that constant offset is fitted
  std::vector<std::pair<int, double>> rms_by_shift;  ///< rigid residual with the frames shifted by k
};

struct LayoutCalibration {
  MarkerLayout layout;              ///< the template with offsets and residuals filled in
  std::vector<MarkerFit> fits;
  RootCheck root;
};

/// Motion frame f pairs with marker frame f + marker_shift. Markers of the template that the
/// capture lacks, or sees in fewer than 10 frames, throw BadInputError naming them.
LayoutCalibration calibrate_layout(const MarkerLayout& templ, const SkeletonProfile& bound_profile,
                                   const Take& solve, const MarkerTrajectories& markers, int marker_shift);

}  // namespace usolver::motion
