#pragma once
// Draws a synthetic subject: body proportions and a marker layout around the calibrated one,
// sized per marker from how real placements vary between people.
#include <vector>

#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/rng.hpp"

namespace usolver::motion {

struct RandomizationConfig {
  double body_scale = 0.10;         ///< every bone scaled by one factor uniform in 1 +- this
  double bone_scale = 0.03;         ///< and each bone by its own factor uniform in 1 +- this
  double marker_spread = 1.0;       ///< multiplies every marker's sigma_mm and slide_mm
  double volume_half_mm = 2000.0;   ///< root placed uniformly in +-this on X and Y (capture volume)
  bool random_heading = true;       ///< subject turned about Z by a uniform angle
};

struct SubjectSample {
  std::vector<double> offset_scale;  ///< per profile joint: scale of its offset from its parent
  double root_scale = 1;             ///< scale of the root trajectory (the body's size)
  std::vector<Vec3> marker_offset_mm;  ///< p_JM per marker, joint frame
};

/// The subject as calibrated: unit scales, the layout's own offsets.
SubjectSample reference_subject(const MarkerLayout& layout, int joints);

/// `rest_offsets_mm` / `parents`: the profile skeleton (a segment's direction is its first
/// child's rest offset; thigh, shank and arm markers slide along it by up to slide_mm).
SubjectSample sample_subject(const RandomizationConfig& config, const MarkerLayout& layout, const BoundLayout& bound,
                             const std::vector<Vec3>& rest_offsets_mm, const std::vector<int>& parents, Rng& rng);

}  // namespace usolver::motion
