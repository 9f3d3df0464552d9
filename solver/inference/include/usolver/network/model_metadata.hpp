#pragma once
// A model file's metadata <-> ModelInfo (no torch: the streaming model and the trainer share it).
#include <string>

#include "usolver/network/model_info.hpp"
#include "usolver/network/safetensors.hpp"

namespace usolver::network {

inline constexpr const char* kModelFormat = "usolver-model";
inline constexpr int kModelFormatVersion = 1;

void write_model_info(const ModelInfo& info, TensorFile& file);
/// Throws BadInputError naming `path` for a foreign file, another format version, unreadable
/// metadata or name lists that disagree with the config's sizes.
ModelInfo read_model_info(const std::string& path, const TensorFile& file);

}  // namespace usolver::network
