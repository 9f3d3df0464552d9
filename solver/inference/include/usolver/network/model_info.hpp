#pragma once
// Everything a model file says about itself besides its weights.
#include <map>
#include <string>
#include <vector>

#include "usolver/network/network_config.hpp"

namespace usolver::network {

struct ModelInfo {
  NetworkConfig config;
  std::vector<std::string> markers;   ///< input slot order (M names)
  std::vector<std::string> joints;    ///< output order (J ASF bone names)
  std::vector<int> parents;           ///< per joint, -1 for the root
  std::vector<float> rest_offsets_mm; ///< J * 3: a reference skeleton (for BVH output), parent frame
  /// Actor models (config.actor) only, M * 3: the mean marker offsets p_JM (mm, joint frame) of
  /// the layout model it trained on. With rest_offsets_mm they are the template actor: the one
  /// the network is told before a calibration exists, and what its actor input is relative to.
  std::vector<float> actor_marker_offsets_mm;
  std::string skeleton_profile;       ///< e.g. cmu-asf-23
  std::string layout;                 ///< e.g. cmu41
  double rate_hz = 120;               ///< capture rate it was trained at
  std::string training;               ///< JSON: command, seed, steps, data, time (the model card's source)
};

}  // namespace usolver::network
