#pragma once
// One calibrated actor: bone offsets and marker offsets in a skeleton profile, as
// usolver-calibrate writes them (ACTOR.json, versioned, mm) and every later take of that actor
// is solved with.
#include <string>
#include <vector>

#include "usolver/fit/kinematic_body.hpp"

namespace usolver::fit {

/// The actor file's format; load_actor refuses other versions.
inline constexpr int kActorFormatVersion = 1;

struct Actor {
  std::string name;                 ///< who, for people ("" = unnamed)
  std::string skeleton;             ///< skeleton profile name, e.g. cmu-asf-23
  std::string layout;               ///< marker layout name, e.g. cmu41
  std::vector<std::string> joints;  ///< the profile's joints, body.parents alongside
  std::vector<std::string> markers; ///< marker names, in the body's marker order
  KinematicBody body;               ///< bone_mm: parent frame, rest-aligned; marker_mm: joint frame
  std::vector<double> residual_mm;  ///< per marker: RMS residual of the calibration
  std::vector<bool> poorly_constrained;  ///< per marker: the motion left it to the prior
  std::vector<bool> bone_poorly_constrained;  ///< per joint: its length was left to the prior
  double rms_mm = 0;                ///< over every marker of the calibration's frames
  std::string source;               ///< what it was calibrated from (file, frames, command)
};

/// Reads and validates an actor file; throws BadInputError naming the file and what is wrong
/// (format version, names, hierarchy, non-finite or implausible offsets).
Actor load_actor(const std::string& path);
void save_actor(const Actor& actor, const std::string& path);

/// "actor 'NAME'", or "the unnamed actor": how messages name it.
std::string actor_label(const Actor& actor);

/// The actor's body in the slot order of a solver (`joints`, `parents`, `markers`): markers the
/// actor lacks keep `fallback`'s (the template) placement. Throws BadInputError, naming `where`,
/// when the actor's skeleton is not the solver's or its bones cannot be a person's against the
/// template's (bone_implausibility: an actor with every bone 1,499 mm is refused).
KinematicBody body_for(const Actor& actor, const std::vector<std::string>& joints, const std::vector<int>& parents,
                       const std::vector<std::string>& markers, const KinematicBody& fallback, const std::string& where);

}  // namespace usolver::fit
