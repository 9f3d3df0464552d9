#include "usolver/network/shipped_models.hpp"

#include "usolver/core/data_dir.hpp"

namespace usolver::network {

std::string shipped_model(const std::string& name) { return data_path("models/" + name + ".safetensors"); }

}  // namespace usolver::network
