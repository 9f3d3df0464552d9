#pragma once
// Model files <-> a UsolverNet and its ModelInfo (internal, torch).
#include <string>

#include "unet.hpp"
#include "usolver/network/model_info.hpp"
#include "usolver/network/safetensors.hpp"

namespace usolver::network {

void save_model(const std::string& path, const UsolverNet& net, const ModelInfo& info);
/// Reads info and weights; throws BadInputError naming the file for anything that does not fit.
UsolverNet load_model(const std::string& path, ModelInfo& info);
/// Copies weights into `net` (names and shapes must match exactly).
void load_weights(const std::string& path, const TensorFile& file, UsolverNet& net);
TensorFile weights_of(const UsolverNet& net);

}  // namespace usolver::network
