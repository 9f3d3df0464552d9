#pragma once
// Draws a synthetic subject: body proportions and a marker layout from the layout model (the
// layout's mean placements, per-axis spreads and groups; docs/data.md "Layout variety").
#include <vector>

#include "usolver/motion/marker_layout.hpp"
#include "usolver/motion/rng.hpp"

namespace usolver::motion {

struct RandomizationConfig {
  double body_scale = 0.10;         ///< every bone scaled by one factor uniform in 1 +- this
  double bone_scale = 0.03;         ///< and each bone by its own factor uniform in 1 +- this
  double marker_spread = 1.0;       ///< multiplies every marker's sigma_mm
  double volume_half_mm = 2000.0;   ///< root placed uniformly in +-this on X and Y (capture volume)
  bool random_heading = true;       ///< subject turned about Z by a uniform angle
  /// Poses no take holds (0: off): each window's shoulders (humerus) turned by a random rotation
  /// of up to this many degrees in their own frames, its hips (femur) by up to half of it, held
  /// over the window, so the arms and legs reach where the training motion never went.
  double limb_rotation_deg = 0;
};

struct SubjectSample {
  std::vector<double> offset_scale;  ///< per profile joint: scale of its offset from its parent
  double root_scale = 1;             ///< scale of the root trajectory (the body's size)
  std::vector<Vec3> marker_offset_mm;  ///< p_JM per marker, joint frame
};

/// True for R... when the layout also has L...: the right twin of a left/right marker pair.
bool is_right_twin(const MarkerLayout& layout, const std::string& name);

/// The subject as calibrated: unit scales, the layout's own offsets.
SubjectSample reference_subject(const MarkerLayout& layout, int joints);

/// `rest_offsets_mm` / `parents`: the profile skeleton. A marker's mean offset scales with its
/// segment (the joint's first child), its deviation with the body; each axis is normal with the
/// marker's sigma_mm (clipped at 2.5 sigma), part of it drawn once per group (MarkerGroup).
SubjectSample sample_subject(const RandomizationConfig& config, const MarkerLayout& layout, const BoundLayout& bound,
                             const std::vector<Vec3>& rest_offsets_mm, const std::vector<int>& parents, Rng& rng);

}  // namespace usolver::motion
