#pragma once
// The model files usolver ships (data_dir()/models), by name: one home for what every tool and
// the plugin run when given no --model.
#include <string>

namespace usolver::network {

inline constexpr const char* kWindowModel = "usolver-cmu41";            ///< usolver-solve's default; ik's skeleton
inline constexpr const char* kStreamingModel = "usolver-cmu41-stream";  ///< usolver-live's default
inline constexpr const char* kActorModel = "usolver-cmu41-actor";       ///< conditioned on the actor
inline constexpr const char* kResnetModel = "resnet-cmu41";             ///< the ResNet baseline

/// data_dir()/models/<name>.safetensors.
std::string shipped_model(const std::string& name);

}  // namespace usolver::network
