#pragma once
// The layout model: how one marker set's placements vary between real actors, fitted to real
// calibrations (usolver-data calibrate) and to population spreads measured on more actors.
// It is a MarkerLayout: mean offsets, per-axis sigma_mm and groups (docs/data.md "Layout variety").
#include <string>
#include <vector>

#include "usolver/motion/marker_layout.hpp"

namespace usolver::motion {

/// Markers with a measured spread and/or a common variation (MarkerGroup).
struct PopulationGroup {
  std::string name;
  std::vector<std::string> markers;
  bool measured = false;             ///< sigma_mm holds a measured per-axis spread for each member
  Vec3 sigma_mm = Vec3::Zero();      ///< per axis of the joint's rest-aligned frame, mm
  Vec3 shared = Vec3::Zero();        ///< MarkerGroup::shared
  bool mirror_y = false;             ///< MarkerGroup::mirror_y
  bool correlated = false;           ///< the members become a MarkerGroup (else only the spread is used)
};

struct PopulationSpread {
  std::string source;                ///< where the figures come from
  double prior_sigma_mm = 15;        ///< unmeasured markers: the spread assumed before any calibration
  double unreliable_residual_mm = 40;  ///< a calibrated offset fitting worse than this is unreliable
  std::vector<PopulationGroup> groups;
};

/// solver/profiles/cmu41_population.json; load throws BadInputError naming the file and entry.
std::string default_population_spread_path();
PopulationSpread load_population_spread(const std::string& path);

/// Fits the model to calibrated layouts of the same marker set (same names and joints, in order):
/// - mean offset: the calibrations' average, each weighted by 1 / residual^2 (a poorly fitting
///   calibration, such as a solve whose foot joints are off, counts little);
/// - sigma_mm per axis: the population's measured spread where it has one; else the calibrations'
///   spread pooled with one pseudo-observation of prior_sigma_mm; never below the residual of an
///   unreliable calibration when it is the only kind there is;
/// - groups: the population's correlated groups.
/// Throws BadInputError when no calibration is given or they do not match.
MarkerLayout fit_layout_model(const std::vector<MarkerLayout>& calibrations, const PopulationSpread& population,
                              const std::string& name);

}  // namespace usolver::motion
