#include "usolver/motion/marker_layout.hpp"
#include "usolver/core/data_dir.hpp"

#include <algorithm>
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
      const auto o = m.at("offset_mm").get<std::vector<double>>();
      if (o.size() != 3) throw BadInputError(path + ": " + where + ": expected offset_mm [x, y, z], got " + std::to_string(o.size()) + " numbers");
      p.offset_mm = Vec3(o[0], o[1], o[2]);
      p.sigma_mm = m.value("sigma_mm", 10.0);
      p.slide_mm = m.value("slide_mm", 0.0);
      p.residual_mm = m.value("residual_mm", -1.0);
      if (!p.offset_mm.allFinite() || p.sigma_mm < 0 || p.slide_mm < 0)
        throw BadInputError(path + ": " + where + ": expected finite offsets and non-negative sigma_mm, slide_mm");
      layout.markers.push_back(p);
    }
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
  out << std::fixed << std::setprecision(2);
  out << "{\n \"name\": " << js(layout.name) << ",\n \"skeleton\": " << js(layout.skeleton)
      << ",\n \"units\": \"mm\",\n \"frame\": \"offset_mm is the marker in its joint's rest-aligned frame "
         "(world axes in the ASF zero pose; C3D axes, Z up)\",\n \"calibration\": "
      << js(layout.calibration) << ",\n \"markers\": [\n";
  for (std::size_t i = 0; i < layout.markers.size(); ++i) {
    const auto& m = layout.markers[i];
    out << "  {\"name\": " << js(m.name) << ", \"joint\": " << js(m.joint) << ", \"offset_mm\": [" << m.offset_mm.x()
        << ", " << m.offset_mm.y() << ", " << m.offset_mm.z() << "], \"sigma_mm\": " << m.sigma_mm
        << ", \"slide_mm\": " << m.slide_mm << ", \"residual_mm\": " << m.residual_mm << "}"
        << (i + 1 < layout.markers.size() ? ",\n" : "\n");
  }
  out << " ]\n}\n";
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
