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
/// A model's description checked as data: one root at joint 0 and parents before children, unique
/// non-empty names, a finite positive rate, finite rest offsets. BadInputError "path: expected X,
/// got Y" otherwise. read_model_info runs it.
void validate_model_info(const std::string& path, const ModelInfo& info);

}  // namespace usolver::network
