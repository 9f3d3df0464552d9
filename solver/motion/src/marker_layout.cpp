#include "usolver/motion/marker_layout.hpp"

#include "usolver/motion/json_vec3.hpp"
#include "usolver/core/data_dir.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "usolver/core/errors.hpp"

namespace usolver::motion {

std::vector<std::string> MarkerLayout::names() const {
  std::vector<std::string> out;
  for (const auto& m : markers) out.push_back(m.name);
  return out;
}

const MarkerGroup* MarkerLayout::group(const std::string& name) const {
  for (const auto& g : groups)
    if (g.name == name) return &g;
  return nullptr;
}

namespace {

// [x, y, z], or one number for all three axes (the isotropic spread of older files).
Vec3 read_axes(const nlohmann::json& v, const std::string& what) {
  if (v.is_number()) return Vec3::Constant(v.get<double>());
  return read_vec3(v, what);
}

}  // namespace

MarkerLayout load_marker_layout(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInputError(path + ": cannot open the marker layout");
  MarkerLayout layout;
  std::string where = "the header";
  try {
    const auto j = nlohmann::json::parse(in);
    layout.name = j.at("name").get<std::string>();
    layout.skeleton = j.at("skeleton").get<std::string>();
    layout.calibration = j.value("calibration", "");
    for (const auto& m : j.at("markers")) {
      MarkerPlacement p;
      p.name = m.at("name").get<std::string>();
      where = "marker " + p.name;
      p.joint = m.at("joint").get<std::string>();
      try {
        p.offset_mm = read_axes(m.at("offset_mm"), "offset_mm");
        if (m.contains("sigma_mm")) p.sigma_mm = read_axes(m.at("sigma_mm"), "sigma_mm");
      } catch (const BadInputError& e) {
        throw BadInputError(path + ": " + where + ": " + e.what());
      }
      p.group = m.value("group", "");
      p.residual_mm = m.value("residual_mm", -1.0);
      if (!p.offset_mm.allFinite() || !p.sigma_mm.allFinite() || (p.sigma_mm.array() < 0).any())
        throw BadInputError(path + ": " + where + ": expected finite offset_mm and a finite, non-negative sigma_mm");
      layout.markers.push_back(p);
    }
    where = "groups";
    for (const auto& g : j.value("groups", nlohmann::json::array())) {
      MarkerGroup group{g.at("name").get<std::string>(), read_axes(g.at("shared"), "shared"), g.value("mirror_y", false)};
      if (!(group.shared.array() >= 0).all() || !(group.shared.array() <= 1).all())
        throw BadInputError(path + ": group " + group.name + ": expected shared in [0, 1] per axis");
      layout.groups.push_back(group);
    }
    for (const auto& p : layout.markers)
      if (!p.group.empty() && !layout.group(p.group))
        throw BadInputError(path + ": marker " + p.name + ": group '" + p.group + "' is not in groups[]");
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(path + ": " + where + ": expected a marker layout (name, skeleton, markers[]): " + e.what());
  }
  if (layout.markers.empty()) throw BadInputError(path + ": expected at least one marker");
  return layout;
}

void save_marker_layout(const MarkerLayout& layout, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw BadInputError(path + ": cannot write the marker layout");
  auto js = [](const std::string& s) { return nlohmann::json(s).dump(); };
  auto axes = [](const Vec3& v) {
    char b[96];
    std::snprintf(b, sizeof b, "[%.2f, %.2f, %.2f]", v.x(), v.y(), v.z());
    return std::string(b);
  };
  out << std::fixed << std::setprecision(2);
  out << "{\n \"name\": " << js(layout.name) << ",\n \"skeleton\": " << js(layout.skeleton)
      << ",\n \"units\": \"mm\",\n \"frame\": \"offset_mm is the marker in its joint's rest-aligned frame "
         "(world axes in the ASF zero pose; C3D axes, Z up)\",\n \"calibration\": "
      << js(layout.calibration) << ",\n \"markers\": [\n";
  for (std::size_t i = 0; i < layout.markers.size(); ++i) {
    const auto& m = layout.markers[i];
    out << "  {\"name\": " << js(m.name) << ", \"joint\": " << js(m.joint) << ", \"offset_mm\": " << axes(m.offset_mm)
        << ", \"sigma_mm\": " << axes(m.sigma_mm) << (m.group.empty() ? "" : ", \"group\": " + js(m.group))
        << ", \"residual_mm\": " << m.residual_mm << "}" << (i + 1 < layout.markers.size() ? ",\n" : "\n");
  }
  out << " ]";
  if (!layout.groups.empty()) {
    out << ",\n \"groups\": [\n";
    for (std::size_t i = 0; i < layout.groups.size(); ++i) {
      const auto& g = layout.groups[i];
      out << "  {\"name\": " << js(g.name) << ", \"shared\": " << axes(g.shared) << ", \"mirror_y\": "
          << (g.mirror_y ? "true" : "false") << "}" << (i + 1 < layout.groups.size() ? ",\n" : "\n");
    }
    out << " ]";
  }
  out << "\n}\n";
}

std::string default_marker_layout_path() { return data_path("profiles/cmu41_layout.json"); }

BoundLayout bind_layout(const MarkerLayout& layout, const std::vector<std::string>& profile_joints) {
  BoundLayout b;
  for (const auto& m : layout.markers) {
    const auto it = std::find(profile_joints.begin(), profile_joints.end(), m.joint);
    if (it == profile_joints.end())
      throw BadInputError("marker layout " + layout.name + ": marker " + m.name + " rides joint '" + m.joint +
                          "', which the skeleton profile does not have");
    b.joint.push_back(static_cast<int>(it - profile_joints.begin()));
    b.offset_mm.push_back(m.offset_mm);
  }
  return b;
}

std::vector<float> flat_offsets_mm(const BoundLayout& layout) {
  std::vector<float> out;
  out.reserve(layout.offset_mm.size() * 3);
  for (const auto& o : layout.offset_mm)
    for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(o[k]));
  return out;
}

}  // namespace usolver::motion
