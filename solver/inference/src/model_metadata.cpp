#include "usolver/network/model_metadata.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "usolver/core/data_dir.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/core/printable.hpp"
#include "usolver/network/installed_layouts.hpp"

namespace usolver::network {

void write_model_info(const ModelInfo& info, TensorFile& f) {
  f.metadata["format"] = kModelFormat;
  f.metadata["format_version"] = std::to_string(kModelFormatVersion);
  f.metadata["config"] = info.config.to_json();
  f.metadata["markers"] = nlohmann::json(info.markers).dump();
  f.metadata["joints"] = nlohmann::json(info.joints).dump();
  f.metadata["parents"] = nlohmann::json(info.parents).dump();
  f.metadata["rest_offsets_mm"] = nlohmann::json(info.rest_offsets_mm).dump();
  if (info.config.actor) f.metadata["actor_marker_offsets_mm"] = nlohmann::json(info.actor_marker_offsets_mm).dump();
  f.metadata["skeleton_profile"] = info.skeleton_profile;
  f.metadata["layout"] = info.layout;
  f.metadata["rate_hz"] = std::to_string(info.rate_hz);
  f.metadata["training"] = info.training;
  f.metadata["input"] = info.config.causal
                            ? "each frame centred on the mean of its observed markers (kept through empty frames), metres, "
                              "observed flag as a 4th channel; the anchor's step from the previous frame in cm"
                            : "window centred on the mean of its observed markers, metres, observed flag as a 4th channel";
}

ModelInfo read_model_info(const std::string& path, const TensorFile& f) {
  auto meta = [&](const char* key) {
    const auto it = f.metadata.find(key);
    if (it == f.metadata.end()) throw BadInputError(path + ": not a usolver model: metadata has no '" + key + "'");
    return it->second;
  };
  if (meta("format") != kModelFormat) throw BadInputError(path + ": expected format " + kModelFormat + ", got " + meta("format"));
  if (meta("format_version") != std::to_string(kModelFormatVersion))
    throw BadInputError(path + ": expected model format version " + std::to_string(kModelFormatVersion) + ", got " + meta("format_version"));
  ModelInfo info;
  try {
    info.config = NetworkConfig::from_json(meta("config"));
    info.markers = nlohmann::json::parse(meta("markers")).get<std::vector<std::string>>();
    info.joints = nlohmann::json::parse(meta("joints")).get<std::vector<std::string>>();
    info.parents = nlohmann::json::parse(meta("parents")).get<std::vector<int>>();
    info.rest_offsets_mm = nlohmann::json::parse(meta("rest_offsets_mm")).get<std::vector<float>>();
    info.rate_hz = std::stod(meta("rate_hz"));
    if (info.config.actor) info.actor_marker_offsets_mm = nlohmann::json::parse(meta("actor_marker_offsets_mm")).get<std::vector<float>>();
  } catch (const BadInputError& e) {
    throw BadInputError(path + ": " + e.what());
  } catch (const std::exception& e) {
    throw BadInputError(path + ": unreadable model metadata: " + e.what());
  }
  info.skeleton_profile = meta("skeleton_profile");
  info.layout = meta("layout");
  info.training = f.metadata.count("training") ? f.metadata.at("training") : "";
  const auto& c = info.config;
  if (static_cast<int>(info.markers.size()) != c.markers || static_cast<int>(info.joints.size()) != c.joints ||
      static_cast<int>(info.parents.size()) != c.joints || static_cast<int>(info.rest_offsets_mm.size()) != 3 * c.joints)
    throw BadInputError(path + ": expected " + std::to_string(c.markers) + " marker names and " + std::to_string(c.joints) +
                        " joints (names, parents, rest offsets) as the config says, got " + std::to_string(info.markers.size()) +
                        " and " + std::to_string(info.joints.size()));
  if (c.actor && static_cast<int>(info.actor_marker_offsets_mm.size()) != 3 * c.markers)
    throw BadInputError(path + ": expected " + std::to_string(3 * c.markers) + " actor_marker_offsets_mm (an actor model's template), got " +
                        std::to_string(info.actor_marker_offsets_mm.size()));
  validate_model_info(path, info);
  return info;
}

void validate_model_info(const std::string& path, const ModelInfo& info) {
  auto bad = [&](const std::string& what) { throw BadInputError(path + ": " + what); };
  // Joint 0 the one root, every other joint's parent before it: no cycle, no self-parent, no
  // index out of range, and forward kinematics in one pass.
  for (std::size_t j = 0; j < info.parents.size(); ++j) {
    const int p = info.parents[j];
    if (j == 0 && p != -1) bad("expected joint 0 (" + info.joints[0] + ") to be the root (parent -1), got parent " + std::to_string(p));
    if (j > 0 && (p < 0 || p >= static_cast<int>(j)))
      bad("expected the parent of joint " + std::to_string(j) + " (" + info.joints[j] + ") in 0.." + std::to_string(j - 1) +
          " (parents precede their children, one root), got " + std::to_string(p));
  }
  auto unique = [&](const std::vector<std::string>& names, const char* what) {
    for (std::size_t a = 0; a < names.size(); ++a) {
      if (names[a].empty()) bad(std::string("expected named ") + what + "s, got an empty name at " + std::to_string(a));
      for (std::size_t b = a + 1; b < names.size(); ++b)
        if (names[a] == names[b]) bad(std::string("expected unique ") + what + " names, got '" + names[a] + "' twice");
    }
  };
  unique(info.joints, "joint");
  unique(info.markers, "marker");
  if (!std::isfinite(info.rate_hz) || info.rate_hz <= 0 || info.rate_hz > 10000)
    bad("expected rate_hz in (0, 10000] frames per second, got " + std::to_string(info.rate_hz));
  for (std::size_t k = 0; k < info.rest_offsets_mm.size(); ++k)
    if (!std::isfinite(info.rest_offsets_mm[k])) bad("expected finite rest_offsets_mm, got " + std::to_string(info.rest_offsets_mm[k]));
  for (const float v : info.actor_marker_offsets_mm)
    if (!std::isfinite(v) || std::abs(v) > 1000) bad("expected actor_marker_offsets_mm finite and within 1 m, got " + std::to_string(v));
  if (info.skeleton_profile.empty()) bad("expected a skeleton_profile name, got none");
  if (info.layout.empty()) bad("expected a marker layout name, got none");
  // The names are of profiles this installation has: the tools that calibrate, evaluate and
  // report read the layout and skeleton by the model's names.
  const auto& layouts = installed_layouts();
  const auto layout = layouts.find(info.layout);
  if (layout == layouts.end()) {
    std::string known;
    for (const auto& [name, skeleton] : layouts) known += (known.empty() ? "" : ", ") + name;
    bad("expected a marker layout installed here (" + (known.empty() ? std::string("none found") : known) + "), got '" +
        printable(info.layout) + "'; a model trained on another layout needs its layout JSON in " + data_path("profiles/layouts"));
  }
  if (layout->second != info.skeleton_profile)
    bad("expected skeleton profile '" + layout->second + "' (layout " + info.layout + "'s), got '" + printable(info.skeleton_profile) + "'");
}

}  // namespace usolver::network
