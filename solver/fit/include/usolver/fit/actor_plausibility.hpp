#pragma once
// Whether a calibrated actor can be a person: a calibration fits whatever it is given (random
// markers, a 10x giant, a left/right swap) and reports a residual, so its result is checked
// before anything solves with it.
#include <cstdint>
#include <string>
#include <vector>

#include "usolver/fit/kinematic_body.hpp"

namespace usolver::fit {

struct PlausibilityLimits {
  double max_median_residual_mm = 50;  ///< the median over markers of each one's median residual (real
                                       ///< calibrations: 5-20 mm; medians, so that corrupted markers and
                                       ///< frames, up to a fifth of each marker's in the paper's noise, do not count)
  double min_judged_bone_mm = 150;     ///< the long bones (limbs, clavicles): a hand's or a toe's, which noisy
                                       ///< markers barely pin, is no sign of garbage
  double min_bone_ratio = 0.6;         ///< each long bone against the template's length
  double max_bone_ratio = 1.6;         ///< (the population's people lie within 0.75..1.3 of it)
  double min_spread_mm = 300;          ///< the observed markers of a frame span at least this ...
  double max_spread_mm = 3000;         ///< ... and at most this: one body's reach
  double max_distance_mm = 20'000;     ///< from the world origin: a capture volume
};

/// Why `body`'s bones cannot be a person's against `templ`'s (each of min_judged_bone_mm or more within
/// min..max_bone_ratio of it), or "": the check a given actor file gets too.
std::string bone_implausibility(const KinematicBody& body, const KinematicBody& templ, const std::vector<std::string>& joints,
                                const PlausibilityLimits& limits = {});

/// Why `body` (joints named by `joints`, calibrated from `templ` on `frames` frames of markers in the layout's slots, mm
/// world; `picked` the frames it used) cannot be a person, or "" when it can: markers that cannot
/// be one body's, a median of the per-marker residuals `marker_residual_mm` (each marker's median
/// over the picked frames, MarkerResidual::median_mm; markers never seen: < 0) above the limit, a
/// bone out of proportion.
std::string implausibility(const KinematicBody& body, const KinematicBody& templ, const std::vector<std::string>& joints,
                           const std::vector<double>& marker_residual_mm, const float* xyz_mm,
                           const std::uint8_t* observed, const std::vector<int>& picked, const PlausibilityLimits& limits = {});

}  // namespace usolver::fit
