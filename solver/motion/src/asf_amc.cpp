#include "usolver/motion/asf_amc.hpp"

#include <cmath>
#include <map>

#include "text_lines.hpp"

namespace usolver::motion {
namespace {

using detail::split;
using detail::TextLines;

constexpr double kDegToRad = M_PI / 180.0;

// An ASF "axis ... XYZ" or rotation in axis order "XYZ" rotates about X first: R = Rz Ry Rx.
Mat3 ordered_rotation(const std::string& order, const Vec3& xyz_rad) {
  std::string reversed(order.rbegin(), order.rend());
  Vec3 angles;
  for (int i = 0; i < 3; ++i) angles[i] = xyz_rad[reversed[i] == 'X' ? 0 : reversed[i] == 'Y' ? 1 : 2];
  return euler_to_matrix(reversed, angles);
}

Vec3 vec3(const TextLines& in, const std::vector<std::string>& t, std::size_t from) {
  if (t.size() < from + 3) in.fail("expected three numbers after '" + t[0] + "'");
  return {in.number(t[from]), in.number(t[from + 1]), in.number(t[from + 2])};
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

void check_order(const TextLines& in, const std::string& order) {
  if (order.size() != 3 || order.find('X') == std::string::npos || order.find('Y') == std::string::npos ||
      order.find('Z') == std::string::npos)
    in.fail("expected an axis order of X, Y and Z, got '" + order + "'");
}

}  // namespace

AsfSkeleton read_asf(const std::string& path) {
  TextLines in(path);
  AsfSkeleton asf;
  asf.path = path;
  std::string section, line;
  AsfBone* bone = nullptr;
  std::map<std::string, std::string> parent_of;
  std::vector<std::string> hierarchy_order;
  while (in.next(line)) {
    const auto t = split(line);
    if (t.empty() || t[0][0] == '#') continue;
    if (t[0][0] == ':') {
      section = t[0];
      continue;
    }
    if (section == ":units") {
      if (t[0] == "length" && t.size() > 1) asf.length_unit = in.number(t[1]);
      if (t[0] == "angle" && t.size() > 1) asf.degrees = t[1] != "rad";
    } else if (section == ":root") {
      if (t[0] == "order") {
        asf.root_order.clear();
        for (std::size_t i = 1; i < t.size(); ++i) asf.root_order.push_back(upper(t[i]));
      } else if (t[0] == "axis" && t.size() > 1) {
        asf.root_axis_order = upper(t[1]);
        check_order(in, asf.root_axis_order);
      } else if (t[0] == "position") {
        asf.root_position = vec3(in, t, 1);
      } else if (t[0] == "orientation") {
        asf.root_orientation_deg = vec3(in, t, 1);
      }
    } else if (section == ":bonedata") {
      if (t[0] == "begin") {
        asf.bones.emplace_back();
        bone = &asf.bones.back();
      } else if (!bone) {
        in.fail("expected 'begin' before bone data, got '" + t[0] + "'");
      } else if (t[0] == "end") {
        if (bone->name.empty()) in.fail("a bone without a name");
        bone = nullptr;
      } else if (t[0] == "name" && t.size() > 1) {
        bone->name = t[1];
      } else if (t[0] == "direction") {
        bone->direction = vec3(in, t, 1);
      } else if (t[0] == "length" && t.size() > 1) {
        bone->length = in.number(t[1]);
      } else if (t[0] == "axis") {
        bone->axis_deg = vec3(in, t, 1);
        bone->axis_order = t.size() > 4 ? upper(t[4]) : "XYZ";
        check_order(in, bone->axis_order);
      } else if (t[0] == "dof") {
        for (std::size_t i = 1; i < t.size(); ++i) {
          const std::string d = upper(t[i]);
          if (d == "RX" || d == "RY" || d == "RZ") bone->dofs.push_back(static_cast<char>(std::tolower(d[1])));
          else in.fail("bone " + bone->name + ": expected dof rx, ry or rz, got '" + t[i] + "' (translating bones are not supported)");
        }
      }  // limits, id, bodymass, ...: nothing forward kinematics needs
    } else if (section == ":hierarchy") {
      if (t[0] == "begin" || t[0] == "end") continue;
      for (std::size_t i = 1; i < t.size(); ++i) {
        if (parent_of.count(t[i])) in.fail("bone '" + t[i] + "' has two parents in :hierarchy");
        parent_of[t[i]] = t[0];
        hierarchy_order.push_back(t[i]);
      }
    }
  }
  if (asf.bones.empty()) throw BadInputError(path + ": expected :bonedata with at least one bone, found none");
  if (asf.root_order.empty()) asf.root_order = {"TX", "TY", "TZ", "RX", "RY", "RZ"};
  // Order bones parents-first by walking the hierarchy from the root.
  std::map<std::string, const AsfBone*> by_name;
  for (const auto& b : asf.bones) by_name[b.name] = &b;
  std::vector<AsfBone> ordered;
  std::vector<std::string> frontier{"root"};
  for (std::size_t k = 0; k < frontier.size(); ++k) {
    for (const auto& child : hierarchy_order) {
      if (parent_of[child] != frontier[k]) continue;
      const auto it = by_name.find(child);
      if (it == by_name.end()) throw BadInputError(path + ": :hierarchy names bone '" + child + "', which :bonedata lacks");
      ordered.push_back(*it->second);
      ordered.back().parent = frontier[k];
      frontier.push_back(child);
    }
  }
  if (ordered.size() != asf.bones.size())
    throw BadInputError(path + ": " + std::to_string(asf.bones.size() - ordered.size()) +
                        " bones are not reachable from root in :hierarchy");
  asf.bones = std::move(ordered);
  return asf;
}

Skeleton to_world_skeleton(const AsfSkeleton& asf) {
  const WorldFrame w = asf_to_c3d(asf.length_unit);
  Skeleton s;
  s.names.push_back("root");
  s.parents.push_back(-1);
  s.offsets_mm.push_back(w.A * asf.root_position * w.mm_per_unit);
  for (const auto& b : asf.bones) {
    const int p = s.find(b.parent);
    s.names.push_back(b.name);
    s.parents.push_back(p);
    // A bone starts where its parent bone ends; children of the root start at the root.
    Vec3 offset = Vec3::Zero();
    if (p > 0) {
      const AsfBone& pb = asf.bones[static_cast<std::size_t>(p - 1)];
      offset = pb.direction.normalized() * pb.length;
    }
    s.offsets_mm.push_back(w.A * offset * w.mm_per_unit);
  }
  return s;
}

Take read_amc(const AsfSkeleton& asf, const std::string& path, double rate_hz) {
  TextLines in(path);
  Take take;
  take.skeleton = to_world_skeleton(asf);
  const int joints = take.skeleton.size();
  const WorldFrame w = asf_to_c3d(asf.length_unit);
  const double angle = asf.degrees ? kDegToRad : 1.0;

  // Per joint: C and C^T in world axes, so that local = A C M C^T A^T.
  std::vector<Mat3> C(joints), Ct(joints);
  C[0] = w.A * ordered_rotation(asf.root_axis_order, asf.root_orientation_deg * kDegToRad);
  for (int j = 1; j < joints; ++j) {
    const AsfBone& b = asf.bones[static_cast<std::size_t>(j - 1)];
    C[j] = w.A * ordered_rotation(b.axis_order, b.axis_deg * kDegToRad);
  }
  for (int j = 0; j < joints; ++j) Ct[j] = C[j].transpose();
  std::map<std::string, int> index;
  for (int j = 0; j < joints; ++j) index[take.skeleton.names[j]] = j;

  take.motion.name = path;
  take.motion.rate_hz = rate_hz;
  std::string line;
  std::vector<Quat> frame_local;
  Vec3 root = Vec3::Zero();
  bool have_frame = false;
  auto flush = [&] {
    if (!have_frame) return;
    take.motion.root_mm.push_back(root);
    take.motion.local.insert(take.motion.local.end(), frame_local.begin(), frame_local.end());
  };
  while (in.next(line)) {
    if (line.empty() || line[0] == '#' || line[0] == ':') continue;
    const auto t = split(line);
    if (t.empty()) continue;
    if (t.size() == 1 && std::isdigit(static_cast<unsigned char>(t[0][0]))) {
      flush();
      const int number = static_cast<int>(in.number(t[0]));
      if (!have_frame) take.motion.first_frame = number;
      else if (number != take.motion.first_frame + take.motion.frame_count())
        in.fail("expected frame " + std::to_string(take.motion.first_frame + take.motion.frame_count()) +
                ", got frame " + t[0]);
      have_frame = true;
      frame_local.assign(joints, Quat::Identity());
      root = Vec3::Zero();
      continue;
    }
    if (!have_frame) in.fail("expected a frame number before '" + t[0] + "'");
    const auto it = index.find(t[0]);
    if (it == index.end()) in.fail("bone '" + t[0] + "' is not in " + asf.path);
    const int j = it->second;
    Vec3 xyz = Vec3::Zero(), translation = Vec3::Zero();
    std::string order;
    if (j == 0) {
      if (t.size() != asf.root_order.size() + 1)
        in.fail("root: expected " + std::to_string(asf.root_order.size()) + " values, got " + std::to_string(t.size() - 1));
      for (std::size_t i = 0; i < asf.root_order.size(); ++i) {
        const std::string& ch = asf.root_order[i];
        const double v = in.number(t[i + 1]);
        const int axis = ch[1] - 'X';
        if (ch[0] == 'T') translation[axis] = v;
        else xyz[axis] = v * angle;
      }
      order = asf.root_axis_order;
      root = w.A * translation * w.mm_per_unit;
    } else {
      const AsfBone& b = asf.bones[static_cast<std::size_t>(j - 1)];
      if (t.size() != b.dofs.size() + 1)
        in.fail(b.name + ": expected " + std::to_string(b.dofs.size()) + " values, got " + std::to_string(t.size() - 1));
      for (std::size_t i = 0; i < b.dofs.size(); ++i) xyz[b.dofs[i] - 'x'] = in.number(t[i + 1]) * angle;
      order = b.axis_order;
    }
    const Mat3 local = C[j] * ordered_rotation(order, xyz) * Ct[j];
    frame_local[j] = matrix_to_quaternion(local);
  }
  flush();
  if (take.motion.frame_count() == 0) throw BadInputError(path + ": expected at least one frame, found none");
  return take;
}

}  // namespace usolver::motion
