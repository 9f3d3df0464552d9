#include "usolver/fit/actor.hpp"

#include "usolver/fit/actor_plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "usolver/core/errors.hpp"
#include "usolver/motion/json_vec3.hpp"

namespace usolver::fit {

namespace {

// Anything further than this from its joint or parent is not a human body part (mm).
constexpr double kMaxOffsetMm = 1500;

Vec3 read_vec3(const nlohmann::json& v, const std::string& what) {
  const Vec3 out = motion::read_vec3(v, what);
  if (out.norm() > kMaxOffsetMm)
    throw BadInputError(what + ": expected a finite offset under " + std::to_string(static_cast<int>(kMaxOffsetMm)) + " mm, got " + v.dump());
  return out;
}

nlohmann::json vec3(const Vec3& v) {
  auto r = [](double x) { return std::round(x * 100) / 100; };
  return {r(v.x()), r(v.y()), r(v.z())};
}

int index_of(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace

Actor load_actor(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInputError(path + ": cannot open the actor file");
  Actor a;
  std::string where = "the header";
  try {
    const auto j = nlohmann::json::parse(in);
    if (j.value("format", "") != "usolver-actor")
      throw BadInputError("expected \"format\": \"usolver-actor\", got " + (j.contains("format") ? j.at("format").dump() : "none"));
    const int version = j.at("version").get<int>();
    if (version != kActorFormatVersion)
      throw BadInputError("expected version " + std::to_string(kActorFormatVersion) + ", got " + std::to_string(version));
    if (j.value("units", "") != "mm") throw BadInputError("expected \"units\": \"mm\"");
    a.name = j.value("name", "");
    a.skeleton = j.at("skeleton").get<std::string>();
    a.layout = j.at("layout").get<std::string>();
    a.rms_mm = j.value("rms_mm", 0.0);
    a.source = j.value("source", "");
    for (const auto& b : j.at("joints")) {
      const std::string name = b.at("name").get<std::string>();
      where = "joint " + name;
      if (index_of(a.joints, name) >= 0) throw BadInputError("appears twice");
      const std::string parent = b.at("parent").get<std::string>();
      const int p = parent.empty() ? -1 : index_of(a.joints, parent);
      if (a.joints.empty() != parent.empty())
        throw BadInputError(a.joints.empty() ? "expected the root (parent \"\") first" : "expected a parent");
      if (!parent.empty() && p < 0) throw BadInputError("parent '" + parent + "' is not an earlier joint");
      a.joints.push_back(name);
      a.body.parents.push_back(p);
      a.body.bone_mm.push_back(p < 0 ? Vec3::Zero() : read_vec3(b.at("offset_mm"), "offset_mm"));
      a.bone_poorly_constrained.push_back(b.value("poorly_constrained", false));
    }
    for (const auto& m : j.at("markers")) {
      const std::string name = m.at("name").get<std::string>();
      where = "marker " + name;
      if (index_of(a.markers, name) >= 0) throw BadInputError("appears twice");
      const std::string joint = m.at("joint").get<std::string>();
      const int jm = index_of(a.joints, joint);
      if (jm < 0) throw BadInputError("rides joint '" + joint + "', which is not in joints[]");
      a.markers.push_back(name);
      a.body.marker_joint.push_back(jm);
      a.body.marker_mm.push_back(read_vec3(m.at("offset_mm"), "offset_mm"));
      a.body.marker_sigma_mm.push_back(Vec3::Constant(m.value("sigma_mm", 10.0)));
      a.residual_mm.push_back(m.value("residual_mm", -1.0));
      a.poorly_constrained.push_back(m.value("poorly_constrained", false));
    }
  } catch (const BadInputError& e) {
    throw BadInputError(path + ": " + where + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw BadInputError(path + ": " + where + ": expected an actor file (format, version, skeleton, layout, joints[], markers[]): " + e.what());
  }
  if (a.joints.empty() || a.markers.empty()) throw BadInputError(path + ": expected at least one joint and one marker");
  return a;
}

void save_actor(const Actor& a, const std::string& path) {
  nlohmann::json joints = nlohmann::json::array(), markers = nlohmann::json::array();
  for (int j = 0; j < a.body.joints(); ++j) {
    nlohmann::json b{{"name", a.joints[j]}, {"parent", a.body.parents[j] < 0 ? "" : a.joints[a.body.parents[j]]}};
    if (j > 0) b["offset_mm"] = vec3(a.body.bone_mm[j]);
    if (j < static_cast<int>(a.bone_poorly_constrained.size()) && a.bone_poorly_constrained[j]) b["poorly_constrained"] = true;
    joints.push_back(b);
  }
  for (int m = 0; m < a.body.markers(); ++m) {
    nlohmann::json o{{"name", a.markers[m]}, {"joint", a.joints[a.body.marker_joint[m]]}, {"offset_mm", vec3(a.body.marker_mm[m])}};
    if (m < static_cast<int>(a.residual_mm.size())) o["residual_mm"] = std::round(a.residual_mm[m] * 100) / 100;
    if (m < static_cast<int>(a.poorly_constrained.size()) && a.poorly_constrained[m]) o["poorly_constrained"] = true;
    markers.push_back(o);
  }
  const nlohmann::json j{{"format", "usolver-actor"},
                         {"version", kActorFormatVersion},
                         {"units", "mm"},
                         {"frames", "bone offset_mm: the joint in its parent's rest-aligned frame; marker offset_mm: the marker "
                                    "in its joint's rest-aligned frame (world axes in the rest pose, Z up)"},
                         {"name", a.name},
                         {"skeleton", a.skeleton},
                         {"layout", a.layout},
                         {"rms_mm", std::round(a.rms_mm * 100) / 100},
                         {"source", a.source},
                         {"joints", joints},
                         {"markers", markers}};
  std::ofstream out(path);
  if (!out) throw BadInputError(path + ": cannot write the actor file");
  out << j.dump(1) << "\n";
  if (!out) throw BadInputError(path + ": cannot write the actor file");
}

std::string actor_label(const Actor& actor) { return actor.name.empty() ? "the unnamed actor" : "actor '" + actor.name + "'"; }

KinematicBody body_for(const Actor& a, const std::vector<std::string>& joints, const std::vector<int>& parents,
                       const std::vector<std::string>& markers, const KinematicBody& fallback, const std::string& where) {
  if (a.joints != joints)
    throw BadInputError(where + ": the actor's skeleton (" + a.skeleton + ", " + std::to_string(a.joints.size()) +
                        " joints) is not the solver's (" + std::to_string(joints.size()) + " joints" +
                        (a.joints.size() == joints.size() ? ", other names" : "") + ")");
  if (a.body.parents != parents) throw BadInputError(where + ": the actor's hierarchy is not the solver's");
  KinematicBody b = fallback;
  b.bone_mm = a.body.bone_mm;
  int found = 0;
  for (std::size_t m = 0; m < markers.size(); ++m) {
    const int i = index_of(a.markers, markers[m]);
    if (i < 0) continue;
    if (a.body.marker_joint[i] != b.marker_joint[m])
      throw BadInputError(where + ": marker " + markers[m] + " rides " + a.joints[a.body.marker_joint[i]] + " in the actor but " +
                          joints[b.marker_joint[m]] + " in the solver's layout");
    b.marker_mm[m] = a.body.marker_mm[i];
    ++found;
  }
  if (found == 0) throw BadInputError(where + ": none of the solver's markers is in the actor file");
  if (const auto problem = bone_implausibility(b, fallback, joints); !problem.empty())
    throw BadInputError(where + ": not a person's skeleton: " + problem);
  return b;
}

}  // namespace usolver::fit
