#pragma once
// Functional joint centres: where a take's own motion puts each joint, from the markers alone.
// A child segment's markers, seen from its parent segment's frame, turn about the joint between
// them: a sphere fit finds a ball joint's centre, and a hinge's axis (a knee, an elbow), whose
// position along the axis no motion shows and stays where the template has it. A joint that lies
// between its own two markers (within pair_within_mm of their midpoint) is that midpoint.
#include <cstdint>
#include <string>
#include <vector>

#include "usolver/fit/kinematic_body.hpp"

namespace usolver::fit {

struct FunctionalJointOptions {
  double prior_mm = 40;        ///< how far the take may move a centre from the template's
  double noise_mm = 5;         ///< a marker's expected scatter about its sphere (skin, noise)
  double robust_mm = 15;       ///< residuals past this weigh less (swaps, the paper's shifts)
  int max_frames = 1500;       ///< frames used by a fit, evenly spread over the stretch
  double pair_within_mm = 30;  ///< a joint this near its two markers' midpoint is that midpoint
  double max_rms_mm = 8;       ///< a fit whose markers scatter more about their spheres is refused
};

/// One joint's centre, found from the motion.
struct FunctionalJoint {
  int joint = -1;
  std::string method;              ///< "sphere" (the parent's frame), "pair" (midpoint of two markers)
  int frames = 0;                  ///< frames the fit used
  double rms_mm = 0;               ///< the markers' scatter about their spheres, outliers left out ("pair": 0)
  int pinned_axes = 0;             ///< 3: a ball joint's centre; 2: a hinge's axis; fewer: the template decided
  std::vector<Vec3> world_mm;      ///< per frame of the stretch, mm world; NaN where it could not be placed
};

/// The joints `body` (a template: bones and markers roughly right) lets the take place: for each
/// joint with markers of its own whose parent segment (or, when that has too few, its
/// grandparent) carries three points (markers, or a centre already found), a robust sphere fit
/// of its markers in that segment's frame; a joint near the midpoint of its own two markers, that
/// midpoint. `xyz_mm` holds `frames` frames of markers * 3 floats (mm, world; observed flags).
std::vector<FunctionalJoint> functional_joints(const KinematicBody& body, const float* xyz_mm, const std::uint8_t* observed,
                                               int frames, const FunctionalJointOptions& options = {});

}  // namespace usolver::fit
