#pragma once
// Labelled marker positions over a take (what a C3D file holds), independent of the file format.
#include <cstdint>
#include <string>
#include <vector>

namespace usolver::motion {

struct MarkerTrajectories {
  std::vector<std::string> labels;
  int frame_count = 0;
  std::vector<float> positions_mm;  ///< p_WM, frame * labels * 3, world (C3D) frame
  std::vector<std::uint8_t> valid;  ///< frame * labels

  int marker_count() const { return static_cast<int>(labels.size()); }
  /// Index of a label, ignoring case and any "subject:" prefix; -1 when absent.
  int find(const std::string& label) const;
};

/// The capture's markers in the model's slot order (labels matched ignoring case and any
/// "subject:" prefix). Slots the capture lacks are never observed; their names go to `missing`.
MarkerTrajectories to_model_slots(const MarkerTrajectories& capture,
                                      const std::vector<std::string>& slots, std::vector<std::string>* missing);

}  // namespace usolver::motion
