#include "usolver/capture/natnet_subjects.hpp"

#include <cmath>

namespace usolver {

Vec3f natnet_to_world_mm(const NatNetPoint& p, NatNetUp up) noexcept {
  if (up == NatNetUp::z) return {p[0] * 1000.f, p[1] * 1000.f, p[2] * 1000.f};
  return {p[0] * 1000.f, -p[2] * 1000.f, p[1] * 1000.f};
}

NatNetPoint world_mm_to_natnet(const Vec3f& p, NatNetUp up) noexcept {
  if (up == NatNetUp::z) return {p.x / 1000.f, p.y / 1000.f, p.z / 1000.f};
  return {p.x / 1000.f, p.z / 1000.f, -p.y / 1000.f};
}

std::optional<Timecode> natnet_timecode(std::uint32_t tc, std::uint32_t subframe, float rate_hz) noexcept {
  if (tc == 0) return std::nullopt;
  Timecode t;
  t.hours = static_cast<std::uint8_t>(tc >> 24);
  t.minutes = static_cast<std::uint8_t>(tc >> 16);
  t.seconds = static_cast<std::uint8_t>(tc >> 8);
  t.frames = static_cast<std::uint8_t>(tc);
  t.subframe = static_cast<std::uint16_t>(subframe);
  // NatNet does not say the timecode's rate; the capture rate when it is one, else 30.
  if (rate_hz > 0 && rate_hz <= 30) t.rate_num = static_cast<std::uint32_t>(std::lround(rate_hz));
  return t;
}

NatNetSubjects::NatNetSubjects(const NatNetModelDef& model) {
  for (const auto& set : model.marker_sets) {
    if (set.name == "all") continue;
    Subject s{set.name, set.markers, -1};
    for (const auto& b : model.rigid_bodies)
      if (b.name == set.name) s.asset_id = b.id;
    for (const auto& k : model.skeletons)
      if (k.name == set.name) s.asset_id = k.id;
    subjects_.push_back(std::move(s));
  }
}

void NatNetSubjects::to_marker_frames(const NatNetFrame& f, NatNetUp up, std::uint64_t capture_time_ns, float rate_hz,
                                      std::vector<MarkerFrame>& out) const {
  for (const auto& s : subjects_) {
    const NatNetMarkerSet* data = nullptr;
    for (const auto& m : f.marker_sets)
      if (m.name == s.name && m.markers.size() == s.markers.size()) data = &m;
    bool any_labeled = false;
    if (s.asset_id >= 0)
      for (const auto& l : f.labeled) any_labeled = any_labeled || l.model_id == s.asset_id;
    if (!data && !any_labeled) continue;
    MarkerFrame& frame = out.emplace_back();
    frame.subject = s.name;
    frame.frame_number = f.frame;
    frame.capture_time_ns = capture_time_ns;
    frame.frame_rate_hz = rate_hz;
    frame.timecode = natnet_timecode(f.timecode, f.timecode_subframe, rate_hz);
    frame.names = s.markers;
    const auto n = s.markers.size();
    std::vector<NatNetPoint> pos(n, NatNetPoint{0, 0, 0});
    std::vector<bool> seen(n, !any_labeled);  // with labeled markers of the asset, only those seen count
    if (data) pos = data->markers;
    for (const auto& l : f.labeled) {
      if (l.model_id != s.asset_id || s.asset_id < 0 || l.marker_id < 1 || l.marker_id > n) continue;
      pos[l.marker_id - 1] = l.pos;
      seen[l.marker_id - 1] = !l.occluded();
    }
    frame.positions_mm.resize(n);
    frame.validity.assign(n, MarkerValidity::valid);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = pos[i];
      const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
      const bool zero = p[0] == 0.f && p[1] == 0.f && p[2] == 0.f;
      if (!seen[i] || !finite || zero) {
        frame.positions_mm[i] = {};
        frame.validity[i] = MarkerValidity::missing;
      } else {
        frame.positions_mm[i] = natnet_to_world_mm(p, up);
      }
    }
  }
}

}  // namespace usolver
