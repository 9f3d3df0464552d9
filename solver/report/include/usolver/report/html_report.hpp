#pragma once
// One self-contained HTML page (inline SVG, no scripts, nothing fetched) showing a solved take.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace usolver::report {

/// A solved take, in the window Y layout (frames * joints * 9: 6D of R_WJ, then p_WJ in mm, W =
/// the capture frame, Z up), with its markers and optionally a ground truth on the same frames.
struct SolvedTake {
  std::string title;                      ///< e.g. the capture file
  std::vector<std::pair<std::string, std::string>> facts;  ///< shown as a key/value list
  double rate_hz = 0;
  std::int64_t first_frame = 1;           ///< capture frame number of frame 0
  int frames = 0;
  std::vector<std::string> joint_names;
  std::vector<int> parents;               ///< -1 for the root
  std::vector<float> solved;              ///< frames * joints * 9
  std::vector<float> truth;               ///< empty, or frames * joints * 9
  int markers = 0;
  std::vector<float> marker_positions_mm; ///< frames * markers * 3, W
  std::vector<std::uint8_t> marker_observed;  ///< frames * markers
  /// Rows of the metrics table: name, value, unit (filled by the caller from motion/metrics.hpp).
  std::vector<std::pair<std::string, std::pair<double, std::string>>> metrics;
};

struct ReportView {
  std::vector<int> figure_frames;  ///< frame indices for the stick figures (empty: 4 spread out)
  int trajectory_joint = 0;        ///< joint whose trajectory is plotted (the paper's Fig. 9)
};

/// The page. Throws BadInputError when the arrays disagree with the counts.
std::string render_html_report(const SolvedTake& take, const ReportView& view);

}  // namespace usolver::report
