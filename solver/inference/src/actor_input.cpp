#include "usolver/network/actor_input.hpp"

#include <cmath>
#include <string>

#include "usolver/core/errors.hpp"

namespace usolver::network {

ActorOffsets template_actor(const ModelInfo& info) {
  if (!info.config.actor) throw BadInputError("this model takes no actor input (its config has no \"actor\")");
  return {info.actor_marker_offsets_mm, info.rest_offsets_mm};
}

void actor_features(const ModelInfo& info, const ActorOffsets& actor, float* marker_features, float* bone_features) {
  const std::size_t M = info.markers.size(), J = info.joints.size();
  if (!info.config.actor) throw BadInputError("this model takes no actor input (its config has no \"actor\")");
  if (actor.marker_mm.size() != 3 * M || actor.bone_mm.size() != 3 * J)
    throw BadInputError("actor input: expected " + std::to_string(3 * M) + " marker and " + std::to_string(3 * J) +
                        " bone values (the model's slots), got " + std::to_string(actor.marker_mm.size()) + " and " +
                        std::to_string(actor.bone_mm.size()));
  for (std::size_t k = 0; k < 3 * M; ++k) {
    if (!std::isfinite(actor.marker_mm[k])) throw BadInputError("actor input: marker offset " + std::to_string(k / 3) + " is not finite");
    marker_features[k] = (actor.marker_mm[k] - info.actor_marker_offsets_mm[k]) / kActorFeatureScaleMm;
  }
  for (std::size_t k = 0; k < 3 * J; ++k) {
    if (!std::isfinite(actor.bone_mm[k])) throw BadInputError("actor input: bone offset " + std::to_string(k / 3) + " is not finite");
    bone_features[k] = k < 3 ? 0.0f : (actor.bone_mm[k] - info.rest_offsets_mm[k]) / kActorFeatureScaleMm;
  }
}

}  // namespace usolver::network
