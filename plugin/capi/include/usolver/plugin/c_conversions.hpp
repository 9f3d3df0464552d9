#pragma once
// Value conversions between the C ABI's structs (usolver.h) and the C++ types, both ways: the
// library (c_api.cpp) and its C++ client (plugin_engine.cpp) use the same ones.
#include "usolver.h"
#include "usolver/wire/pose_frame.hpp"
#include "usolver/wire/timecode.hpp"

namespace usolver::c_abi {

inline usolver_timecode to_c(const Timecode& t) {
  return {t.hours, t.minutes, t.seconds, t.frames, t.subframe, t.subframes_per_frame,
          t.rate_num, t.rate_den, static_cast<std::uint8_t>(t.drop_frame)};
}

inline Timecode from_c(const usolver_timecode& t) {
  return {t.hours, t.minutes, t.seconds, t.frames, t.subframe, t.subframes_per_frame,
          t.rate_num, t.rate_den, t.drop_frame != 0};
}

inline Vec3f vec_from_c(const float* v) { return {v[0], v[1], v[2]}; }

inline usolver_joint_pose to_c(const JointPose& j) {
  const auto q = [](const Quatf& r, float* out) { out[0] = r.w, out[1] = r.x, out[2] = r.y, out[3] = r.z; };
  const auto v = [](const Vec3f& p, float* out) { out[0] = p.x, out[1] = p.y, out[2] = p.z; };
  usolver_joint_pose c;
  q(j.local_rotation, c.local_rotation);
  v(j.local_translation, c.local_translation);
  q(j.global_rotation, c.global_rotation);
  v(j.global_translation, c.global_translation);
  return c;
}

inline JointPose from_c(const usolver_joint_pose& c) {
  const auto q = [](const float* r) { return Quatf{r[0], r[1], r[2], r[3]}; };
  return {q(c.local_rotation), vec_from_c(c.local_translation), q(c.global_rotation), vec_from_c(c.global_translation)};
}

}  // namespace usolver::c_abi
