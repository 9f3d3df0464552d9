#include "usolver/plugin/marker_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace usolver {

MarkerMapper::MarkerMapper(std::vector<std::string> slots, float max_distance_mm)
    : slots_(std::move(slots)), max_distance_sq_(max_distance_mm * max_distance_mm) {
  for (std::size_t i = 0; i < slots_.size(); ++i) slot_of_.emplace(canonical_marker_label(slots_[i]), static_cast<int>(i));
}

void MarkerMapper::rebuild(const std::vector<std::string>& names) {
  cached_names_ = names;
  cached_slot_.assign(names.size(), -1);
  std::vector<bool> taken(slots_.size(), false);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto canonical = canonical_marker_label(names[i]);
    const auto it = slot_of_.find(canonical);
    if (it == slot_of_.end()) {
      if (!unknown_log_full() && reported_unknown_.insert(names[i]).second) new_unknown_.push_back(names[i]);
      continue;
    }
    if (taken[it->second]) {
      cached_slot_[i] = -2;
      continue;
    }
    taken[it->second] = true;
    cached_slot_[i] = it->second;
  }
}

MappingReport MarkerMapper::map(const MarkerFrame& frame, float* positions_mm, std::uint8_t* observed) {
  if (frame.names != cached_names_) rebuild(frame.names);
  std::memset(positions_mm, 0, sizeof(float) * 3 * slots_.size());
  std::memset(observed, 0, slots_.size());
  MappingReport report;
  for (std::size_t i = 0; i < cached_slot_.size(); ++i) {
    const int slot = cached_slot_[i];
    if (slot == -1) {
      ++report.unknown;
      continue;
    }
    if (slot == -2) {
      ++report.duplicates;
      continue;
    }
    if (frame.validity[i] != MarkerValidity::valid) continue;
    const auto& p = frame.positions_mm[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++report.non_finite;
      continue;
    }
    // In double: a marker at 1e20 mm must not overflow into a pass.
    const double d2 = static_cast<double>(p.x) * p.x + static_cast<double>(p.y) * p.y + static_cast<double>(p.z) * p.z;
    if (max_distance_sq_ > 0 && d2 > static_cast<double>(max_distance_sq_)) {
      ++report.out_of_range;
      continue;
    }
    float* dst = positions_mm + 3 * slot;
    dst[0] = p.x;
    dst[1] = p.y;
    dst[2] = p.z;
    observed[slot] = 1;
    ++report.observed;
  }
  return report;
}

std::vector<std::string> MarkerMapper::take_new_unknown_labels() {
  std::vector<std::string> out;
  out.swap(new_unknown_);
  return out;
}

}  // namespace usolver
