#include "usolver/network/network_config.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <tuple>

#include "usolver/core/errors.hpp"

namespace usolver::network {

const std::vector<std::string>& NetworkConfig::architectures() {
  static const std::vector<std::string> names{"usolver", "resnet"};
  return names;
}

const std::vector<std::string>& NetworkConfig::ablations() {
  static const std::vector<std::string> names{"no-man", "tcn-man", "joint-2d", "no-temporal", "no-spatial", "quaternion"};
  return names;
}

std::string NetworkConfig::to_json() const {
  nlohmann::json j{{"frames", frames}, {"markers", markers}, {"joints", joints}, {"d_model", d_model},
                   {"heads", heads},   {"stages", stages},   {"blocks", blocks}, {"ffn_factor", ffn_factor}};
  if (architecture != "usolver") j["architecture"] = architecture;  // likewise
  if (!ablation.empty()) j["ablation"] = ablation;
  if (actor) j["actor"] = true;  // only then, as for causal below
  if (causal) {  // only then: the window models' files and checkpoints keep their config text
    j["causal"] = true;
    j["lookback"] = lookback;
    j["man_kernel"] = man_kernel;
  }
  return j.dump();
}

NetworkConfig NetworkConfig::from_json(const std::string& text) {
  NetworkConfig c;
  try {
    const auto j = nlohmann::json::parse(text);
    for (auto [name, field] : {std::pair{"frames", &c.frames}, {"markers", &c.markers}, {"joints", &c.joints},
                               {"d_model", &c.d_model}, {"heads", &c.heads}, {"stages", &c.stages},
                               {"blocks", &c.blocks}, {"ffn_factor", &c.ffn_factor}})
      *field = j.at(name).get<int>();
    c.architecture = j.value("architecture", std::string("usolver"));
    c.ablation = j.value("ablation", std::string());
    c.causal = j.value("causal", false);
    c.actor = j.value("actor", false);
    if (c.causal) {
      c.lookback = j.at("lookback").get<int>();
      c.man_kernel = j.at("man_kernel").get<int>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(std::string("network config: expected frames, markers, joints, d_model, heads, stages, blocks, ffn_factor: ") + e.what());
  }
  c.validate();
  return c;
}

void NetworkConfig::validate() const {
  // Bounds a real model stays far inside; a file past them is corrupt or crafted, and would make
  // the loader allocate without limit (frames = 100,000 once asked LibTorch for 80 GB).
  for (auto [name, v, most] : {std::tuple{"frames", frames, 1024}, {"markers", markers, 1024}, {"joints", joints, 256},
                               {"d_model", d_model, 4096}, {"heads", heads, 64}, {"stages", stages, 16},
                               {"blocks", blocks, 16}, {"ffn_factor", ffn_factor, 16}})
    if (v <= 0 || v > most)
      throw BadInputError(std::string("network config: expected ") + name + " in 1.." + std::to_string(most) + ", got " + std::to_string(v));
  for (auto [name, v] : {std::pair{"lookback", lookback}, {"man_kernel", man_kernel}})
    if (v <= 0 || v > 1000) throw BadInputError(std::string("network config: expected a positive ") + name + " up to 1000, got " + std::to_string(v));
  const auto known = [](const std::vector<std::string>& names, const std::string& v) {
    return std::find(names.begin(), names.end(), v) != names.end();
  };
  const auto listed = [](const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
  };
  if (!known(architectures(), architecture))
    throw BadInputError("network config: expected architecture " + listed(architectures()) + ", got '" + architecture + "'");
  if (resnet() && causal) throw BadInputError("network config: the resnet baseline has no causal variant");
  if (!ablation.empty() && !known(ablations(), ablation))
    throw BadInputError("network config: unknown ablation '" + ablation + "' (" + listed(ablations()) + ")");
  if (!ablation.empty() && (causal || resnet()))
    throw BadInputError("network config: ablation " + ablation + " is of the window U-Solver, not of a causal or resnet model");
  if (actor && resnet()) throw BadInputError("network config: the resnet baseline takes no actor input");
  if (frames < 3) throw BadInputError("network config: expected frames >= 3 (the acceleration loss), got " + std::to_string(frames));
  if (d_model % heads != 0)
    throw BadInputError("network config: expected d_model a multiple of heads, got " + std::to_string(d_model) + " and " + std::to_string(heads));
}

}  // namespace usolver::network
