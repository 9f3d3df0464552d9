#include "usolver/capture/label_map.hpp"

#include <spdlog/spdlog.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "usolver/core/errors.hpp"
#include "usolver/core/marker_label.hpp"

namespace usolver {

namespace {
std::map<std::string, std::string> read_names(const nlohmann::json& j, const char* key, const std::string& path) {
  std::map<std::string, std::string> out;
  if (!j.contains(key)) return out;
  const auto& m = j.at(key);
  if (!m.is_object()) throw BadInputError(path + ": \"" + key + "\" must be an object of \"from\": \"to\" names");
  for (const auto& [from, to] : m.items()) {
    if (!to.is_string() || to.get<std::string>().empty() || from.empty())
      throw BadInputError(path + ": \"" + key + "\"." + from + " must map a name to a non-empty name");
    out[from] = to.get<std::string>();
  }
  return out;
}
}  // namespace

LabelMap LabelMap::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInputError(path + ": cannot open the label map");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(path + ": not JSON: " + e.what());
  }
  if (!j.is_object()) throw BadInputError(path + ": expected {\"subjects\": {...}, \"markers\": {...}}");
  for (const auto& [key, value] : j.items())
    if (key != "subjects" && key != "markers")
      throw BadInputError(path + ": unknown key \"" + key + "\" (a label map has \"subjects\" and \"markers\")");
  LabelMap map(read_names(j, "subjects", path), read_names(j, "markers", path));
  if (map.size() == 0) throw BadInputError(path + ": the label map maps nothing");
  return map;
}

LabelMap::LabelMap(std::map<std::string, std::string> subjects, std::map<std::string, std::string> markers)
    : subjects_(std::move(subjects)) {
  for (auto& [from, to] : markers) markers_[canonical_marker_label(from)] = std::move(to);
}

std::string LabelMap::subject(const std::string& name) const {
  const auto it = subjects_.find(name);
  return it == subjects_.end() ? name : it->second;
}

std::string LabelMap::marker(const std::string& label) const {
  const auto it = markers_.find(canonical_marker_label(label));
  return it == markers_.end() ? std::string() : it->second;
}

std::string LabelMap::rename_marker(const std::string& label, const std::string& subject) {
  if (markers_.empty()) return label;
  auto to = marker(label);
  if (!to.empty()) return to;
  if (reported_.insert("marker " + label).second) {
    spdlog::warn("label map: marker '{}'{} is not in the map; it keeps its name", label, subject.empty() ? "" : " of " + subject);
    unknown_.push_back(label);
  }
  return label;
}

void LabelMap::apply(MarkerFrame& frame) {
  if (!subjects_.empty()) {
    const auto it = subjects_.find(frame.subject);
    if (it != subjects_.end()) frame.subject = it->second;
    else if (reported_.insert("subject " + frame.subject).second) {
      spdlog::warn("label map: subject '{}' is not in the map; it keeps its name", frame.subject);
      unknown_.push_back(frame.subject);
    }
  }
  for (auto& n : frame.names) n = rename_marker(n, frame.subject);
}

void LabelMap::apply(std::vector<std::string>& labels) {
  for (auto& l : labels) l = rename_marker(l, "");
}

std::vector<std::string> LabelMap::take_unknown() { return std::exchange(unknown_, {}); }

}  // namespace usolver
