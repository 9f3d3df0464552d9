#include "usolver/motion/bvh.hpp"

#include <cmath>

#include "text_lines.hpp"

namespace usolver::motion {
namespace {

using detail::split;
using detail::TextLines;

struct Channel {
  int joint;
  char kind;  // 'P' position, 'R' rotation
  int axis;   // 0 X, 1 Y, 2 Z
};

}  // namespace

Take read_bvh(const std::string& path, const WorldFrame& frame) {
  TextLines in(path);
  Take take;
  Skeleton& s = take.skeleton;
  std::vector<Channel> channels;
  std::vector<std::string> rotation_order;  // per joint, e.g. "ZXY"
  std::vector<int> stack;                   // open joints; -2 marks an End Site
  std::string line;
  bool motion = false;
  int frames = -1;
  while (!motion && in.next(line)) {
    const auto t = split(line);
    if (t.empty()) continue;
    if (t[0] == "ROOT" || t[0] == "JOINT") {
      if (t.size() < 2) in.fail("expected a joint name after " + t[0]);
      if ((t[0] == "ROOT") != s.names.empty()) in.fail("expected one ROOT, first");
      s.names.push_back(t[1]);
      s.parents.push_back(stack.empty() ? -1 : stack.back());
      s.offsets_mm.push_back(Vec3::Zero());
      rotation_order.emplace_back();
      stack.push_back(s.size() - 1);
    } else if (t[0] == "End") {
      stack.push_back(-2);
    } else if (t[0] == "OFFSET") {
      if (stack.empty() || t.size() != 4) in.fail("expected OFFSET x y z inside a joint");
      if (stack.back() >= 0)
        s.offsets_mm[stack.back()] =
            frame.A * Vec3(in.number(t[1]), in.number(t[2]), in.number(t[3])) * frame.mm_per_unit;
    } else if (t[0] == "CHANNELS") {
      if (stack.empty() || stack.back() < 0 || t.size() < 2) in.fail("expected CHANNELS inside a joint");
      const int j = stack.back();
      const auto n = static_cast<std::size_t>(in.number(t[1]));
      if (t.size() != n + 2) in.fail("expected " + t[1] + " channel names");
      for (std::size_t i = 2; i < t.size(); ++i) {
        const std::string& c = t[i];
        if (c.size() != 9 || (c[0] != 'X' && c[0] != 'Y' && c[0] != 'Z') ||
            (c.compare(1, 8, "position") != 0 && c.compare(1, 8, "rotation") != 0))
          in.fail("expected a channel like Xposition or Zrotation, got '" + c + "'");
        channels.push_back({j, c[1] == 'p' ? 'P' : 'R', c[0] - 'X'});
        if (c[1] == 'r') rotation_order[j] += c[0];
        if (rotation_order[j].size() > 3) in.fail("joint " + s.names[j] + ": more than three rotation channels");
      }
    } else if (t[0] == "}") {
      if (stack.empty()) in.fail("unbalanced '}'");
      stack.pop_back();
    } else if (t[0] == "MOTION") {
      motion = true;
    }
  }
  if (s.names.empty()) throw BadInputError(path + ": expected a HIERARCHY with a ROOT, found none");
  if (!stack.empty()) in.fail("expected MOTION after a closed hierarchy");
  double frame_time = 0;
  while (in.next(line)) {
    const auto t = split(line);
    if (t.empty()) continue;
    if (t[0] == "Frames:" && t.size() == 2) frames = static_cast<int>(in.number(t[1]));
    else if (t[0] == "Frame" && t.size() == 3 && t[1] == "Time:") { frame_time = in.number(t[2]); break; }
    else in.fail("expected 'Frames:' and 'Frame Time:', got '" + line + "'");
  }
  if (frames < 0 || frame_time <= 0) in.fail("expected 'Frames: N' and a positive 'Frame Time:'");
  take.motion.name = path;
  take.motion.rate_hz = std::round(1.0 / frame_time * 1000.0) / 1000.0;
  take.motion.first_frame = 1;
  const int joints = s.size();
  bool root_has_position = false;
  for (const auto& c : channels) root_has_position |= c.joint == 0 && c.kind == 'P';
  const Mat3 At = frame.A.transpose();
  std::vector<Vec3> angles(joints);
  while (take.motion.frame_count() < frames && in.next(line)) {
    const auto t = split(line);
    if (t.empty()) continue;
    if (t.size() != channels.size())
      in.fail("expected " + std::to_string(channels.size()) + " channel values, got " + std::to_string(t.size()));
    Vec3 position = Vec3::Zero();
    for (auto& a : angles) a.setZero();
    std::vector<int> filled(joints, 0);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Channel& c = channels[i];
      const double v = in.number(t[i]);
      if (c.kind == 'P') {
        if (c.joint == 0) position[c.axis] = v;
      } else {
        angles[c.joint][filled[c.joint]++] = v * M_PI / 180.0;
      }
    }
    take.motion.root_mm.push_back(frame.A * position * frame.mm_per_unit);
    if (root_has_position) take.motion.root_mm.back() -= s.offsets_mm[0];
    for (int j = 0; j < joints; ++j) {
      Mat3 R = Mat3::Identity();
      for (std::size_t k = 0; k < rotation_order[j].size(); ++k)
        R = R * Eigen::AngleAxisd(angles[j][static_cast<int>(k)], Vec3::Unit(rotation_order[j][k] - 'X')).toRotationMatrix();
      take.motion.local.push_back(matrix_to_quaternion(frame.A * R * At));
    }
  }
  if (take.motion.frame_count() != frames)
    throw BadInputError(path + ": expected " + std::to_string(frames) + " frames (Frames:), got " +
                        std::to_string(take.motion.frame_count()));
  return take;
}

}  // namespace usolver::motion

namespace usolver::motion {

std::vector<std::string> asf_bone_names(const Skeleton& bvh) {
  using Table = std::vector<std::pair<std::string, std::string>>;
  // Names only one family uses, then the three that mean different bones in each.
  static const Table kCommon = {
      {"Hips", "root"}, {"LHipJoint", "lhipjoint"}, {"RHipJoint", "rhipjoint"}, {"LowerBack", "lowerback"},
      {"Head", "head"}, {"LFingers", "lfingers"}, {"RFingers", "rfingers"}, {"LThumb", "lthumb"}, {"RThumb", "rthumb"},
      {"LeftHip", "lfemur"}, {"LeftKnee", "ltibia"}, {"LeftAnkle", "lfoot"}, {"LeftToe", "ltoes"},
      {"RightHip", "rfemur"}, {"RightKnee", "rtibia"}, {"RightAnkle", "rfoot"}, {"RightToe", "rtoes"},
      {"Chest", "upperback"}, {"Chest2", "thorax"}, {"LeftCollar", "lclavicle"}, {"RightCollar", "rclavicle"},
      {"LeftElbow", "lradius"}, {"LeftWrist", "lwrist"}, {"RightElbow", "rradius"}, {"RightWrist", "rwrist"},
      {"LeftUpLeg", "lfemur"}, {"LeftLeg", "ltibia"}, {"LeftFoot", "lfoot"}, {"LeftToeBase", "ltoes"},
      {"RightUpLeg", "rfemur"}, {"RightLeg", "rtibia"}, {"RightFoot", "rfoot"}, {"RightToeBase", "rtoes"},
      {"Spine", "upperback"}, {"Spine1", "thorax"}, {"Neck1", "upperneck"}, {"LeftArm", "lhumerus"},
      {"LeftForeArm", "lradius"}, {"LeftFingerBase", "lhand"}, {"RightArm", "rhumerus"}, {"RightForeArm", "rradius"},
      {"RightFingerBase", "rhand"}};
  static const Table kCgspeed = {{"Neck", "upperneck"}, {"LeftShoulder", "lhumerus"}, {"RightShoulder", "rhumerus"},
                                 {"LeftHand", "lhand"}, {"RightHand", "rhand"}};
  static const Table kMotionBuilder = {{"Neck", "lowerneck"}, {"LeftShoulder", "lclavicle"},
                                       {"RightShoulder", "rclavicle"}, {"LeftHand", "lwrist"}, {"RightHand", "rwrist"}};
  const bool cgspeed = bvh.find("LeftCollar") >= 0 || bvh.find("Chest2") >= 0;
  const Table& family = cgspeed ? kCgspeed : kMotionBuilder;
  std::vector<std::string> out;
  for (const auto& name : bvh.names) {
    std::string asf = name;
    for (const Table* t : {&kCommon, &family})
      for (const auto& [from, to] : *t)
        if (name == from) asf = to;
    out.push_back(asf);
  }
  return out;
}

}  // namespace usolver::motion
