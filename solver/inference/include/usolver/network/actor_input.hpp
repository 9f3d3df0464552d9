#pragma once
// What an actor model (NetworkConfig::actor) is told about the actor, and the features it sees.
#include <vector>

#include "usolver/network/model_info.hpp"

namespace usolver::network {

/// One actor in a model's slot orders, mm, rest-aligned frames.
struct ActorOffsets {
  std::vector<float> marker_mm;  ///< M * 3: p_JM, marker m in the frame of the joint it rides
  std::vector<float> bone_mm;    ///< J * 3: joint j's rest position in its parent's frame (root: ignored)
};

/// The template actor of an actor model: its layout model's mean marker offsets and its
/// reference skeleton (ModelInfo::actor_marker_offsets_mm, rest_offsets_mm).
ActorOffsets template_actor(const ModelInfo& info);

/// The network's actor input: the actor's offsets less the template's, in units of 100 mm;
/// marker_features M * 3, bone_features J * 3 (the root's always 0). The template gives zeros.
/// Throws BadInputError when the sizes are not the model's or a value is not finite.
void actor_features(const ModelInfo& info, const ActorOffsets& actor, float* marker_features, float* bone_features);

/// Features of one unit per 100 mm: a calibration's deviation of 20-60 mm is 0.2-0.6.
inline constexpr float kActorFeatureScaleMm = 100.0f;

}  // namespace usolver::network
