#include "model_io.hpp"

#include "usolver/network/model_metadata.hpp"

#include <nlohmann/json.hpp>

#include "usolver/core/errors.hpp"

namespace usolver::network {

TensorFile weights_of(const UsolverNet& net) {
  TensorFile f;
  for (const auto& p : net->named_parameters()) {
    const auto t = p.value().detach().to(torch::kCPU).contiguous();
    TensorData d;
    d.shape = t.sizes().vec();
    d.values.assign(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
    f.tensors[p.key()] = std::move(d);
  }
  return f;
}

void save_model(const std::string& path, const UsolverNet& net, const ModelInfo& info) {
  TensorFile f = weights_of(net);
  write_model_info(info, f);
  write_safetensors(path, f);
}

void load_weights(const std::string& path, const TensorFile& file, UsolverNet& net) {
  torch::NoGradGuard no_grad;
  std::size_t used = 0;
  for (auto& p : net->named_parameters()) {
    const auto it = file.tensors.find(p.key());
    if (it == file.tensors.end()) throw BadInputError(path + ": the model file lacks tensor " + p.key());
    if (it->second.shape != p.value().sizes().vec())
      throw BadInputError(path + ": tensor " + p.key() + " has shape " + nlohmann::json(it->second.shape).dump() +
                          ", the configuration needs " + nlohmann::json(p.value().sizes().vec()).dump());
    p.value().copy_(torch::from_blob(const_cast<float*>(it->second.values.data()), p.value().sizes(), torch::kFloat));
    ++used;
  }
  if (used != file.tensors.size())
    throw BadInputError(path + ": the model file has " + std::to_string(file.tensors.size() - used) +
                        " tensors this network does not know (a different architecture?)");
}

UsolverNet load_model(const std::string& path, ModelInfo& info) {
  const TensorFile f = read_safetensors(path);
  info = read_model_info(path, f);
  UsolverNet net(info.config);
  load_weights(path, f, net);
  net->eval();
  return net;
}

}  // namespace usolver::network
