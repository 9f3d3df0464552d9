#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "usolver/core/marker_label.hpp"
#include "usolver/wire/marker_frame.hpp"

namespace usolver {

/// What mapping one frame found, for the pipeline's counters.
struct MappingReport {
  int observed = 0;       ///< slots filled with a finite, valid position
  int unknown = 0;        ///< labels that are not in the profile (ignored)
  int duplicates = 0;     ///< labels seen twice in one frame (the first one wins)
  int non_finite = 0;     ///< NaN / infinite positions (treated as occluded)
  int out_of_range = 0;   ///< finite positions farther from the origin than the capture volume allows (treated as missing)
};

/// Maps a frame's labeled markers onto a profile's slots by name (canonical_marker_label:
/// case-insensitive, subject prefix up to the last ':' stripped). The name -> slot table is
/// rebuilt only when the frame's label list changes, so steady-state mapping is a string
/// compare and a copy per marker.
class MarkerMapper {
 public:
  /// `max_distance_mm`: a position farther than this from the world origin is no marker of a
  /// capture volume (treated as missing, counted); 0 = no limit.
  explicit MarkerMapper(std::vector<std::string> slots, float max_distance_mm = 0);

  /// Fills positions_mm (slots * 3, zeros where unobserved) and observed (slots).
  MappingReport map(const MarkerFrame& frame, float* positions_mm, std::uint8_t* observed);

  /// Unknown labels not yet reported; the caller logs them once and they are never returned again.
  /// At most max_reported_unknown names are ever returned (a source inventing labels every frame
  /// cannot grow memory or the log); unknown_log_full() says when further ones go unnamed.
  std::vector<std::string> take_new_unknown_labels();
  bool unknown_log_full() const noexcept { return reported_unknown_.size() >= max_reported_unknown; }
  static constexpr std::size_t max_reported_unknown = 64;
  std::size_t slot_count() const noexcept { return slots_.size(); }

 private:
  void rebuild(const std::vector<std::string>& names);

  std::vector<std::string> slots_;
  float max_distance_sq_ = 0;  // mm^2; 0 = no limit
  std::unordered_map<std::string, int> slot_of_;  // upper-case canonical name -> slot
  std::vector<std::string> cached_names_;
  std::vector<int> cached_slot_;  // per label in the cached list: slot, -1 unknown, -2 duplicate
  std::unordered_set<std::string> reported_unknown_;
  std::vector<std::string> new_unknown_;
};

}  // namespace usolver
