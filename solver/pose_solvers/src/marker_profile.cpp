#include "usolver/solver/marker_profile.hpp"

#include "usolver/motion/json_vec3.hpp"
#include "usolver/core/data_dir.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "usolver/core/errors.hpp"

namespace usolver {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw BadInputError("profile " + path + ": " + what);
}

MarkerBlend read_blend(const std::string& path, const std::string& where, const json& j,
                       const std::unordered_map<std::string, int>& slots) {
  if (!j.is_object() || j.empty()) fail(path, where + ": expected a non-empty {marker: weight} object");
  MarkerBlend blend;
  double sum = 0;
  for (const auto& [name, weight] : j.items()) {
    const auto it = slots.find(name);
    if (it == slots.end()) fail(path, where + ": expected a marker of the profile, got '" + name + "'");
    if (!weight.is_number()) fail(path, where + ": weight of " + name + " is not a number");
    blend.emplace_back(it->second, weight.get<float>());
    sum += weight.get<double>();
  }
  if (std::abs(sum - 1.0) > 1e-3)
    fail(path, where + ": expected weights summing to 1, got " + std::to_string(sum));
  return blend;
}

}  // namespace

MarkerProfile load_marker_profile(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    fail(path, std::string("not valid JSON: ") + e.what());
  }
  try {
    MarkerProfile p;
    p.name = doc.at("name").get<std::string>();
    std::unordered_map<std::string, int> slots;
    for (const auto& m : doc.at("markers")) {
      auto name = m.get<std::string>();
      if (name.empty() || !slots.emplace(name, static_cast<int>(p.markers.size())).second)
        fail(path, "marker names must be unique and non-empty, got '" + name + "' twice or empty");
      p.markers.push_back(std::move(name));
    }
    std::unordered_map<std::string, int> joints;
    for (const auto& j : doc.at("joints")) {
      const auto name = j.at("name").get<std::string>();
      const std::string where = "joint " + name;
      std::int16_t parent = -1;
      if (!j.at("parent").is_null()) {
        const auto it = joints.find(j.at("parent").get<std::string>());
        if (it == joints.end()) fail(path, where + ": expected its parent listed before it");
        parent = static_cast<std::int16_t>(it->second);
      } else if (!p.skeleton.joint_names.empty()) {
        fail(path, where + ": only the first joint may be the root (parent null)");
      }
      if (!joints.emplace(name, static_cast<int>(p.skeleton.joint_names.size())).second)
        fail(path, where + ": duplicate joint name");
      const motion::Vec3 o = motion::read_vec3(j.at("rest_offset_mm"), path + ": " + where + ": rest_offset_mm");
      p.skeleton.joint_names.push_back(name);
      p.skeleton.parents.push_back(parent);
      p.skeleton.rest_offsets.push_back({static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z())});
      const auto& lat = j.at("lateral");
      if (!lat.is_array() || lat.size() != 2) fail(path, where + ": lateral must be [from, to]");
      p.cluster.push_back({read_blend(path, where + " position", j.at("position"), slots),
                           read_blend(path, where + " aim", j.at("aim"), slots),
                           read_blend(path, where + " lateral[0]", lat[0], slots),
                           read_blend(path, where + " lateral[1]", lat[1], slots)});
    }
    if (p.skeleton.joint_names.empty()) fail(path, "expected at least one joint");
    return p;
  } catch (const json::exception& e) {
    fail(path, std::string("missing or mistyped field: ") + e.what());
  }
}

std::string default_profile_path() {
  if (const char* env = std::getenv("USOLVER_PROFILE")) return env;
  return data_path("profiles/cmu41.json");
}

}  // namespace usolver
