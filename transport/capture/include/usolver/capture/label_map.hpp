#pragma once
// --labels MAP.json: a capture's subject and marker names onto the model's, e.g. a Motive marker
// set's "WaistLFront" onto cmu41's "LFWT".
//   {"subjects": {"Skeleton 002": "actor1"}, "markers": {"WaistLFront": "LFWT", ...}}
// Both parts are optional. Markers are matched as labels are everywhere in usolver: their
// "Subject:" prefix stripped, case-insensitively.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "usolver/wire/marker_frame.hpp"

namespace usolver {

class LabelMap {
 public:
  /// Throws BadInputError naming the file and what is wrong.
  static LabelMap load(const std::string& path);
  LabelMap() = default;
  LabelMap(std::map<std::string, std::string> subjects, std::map<std::string, std::string> markers);

  /// The subject's new name (unchanged when the map has none).
  std::string subject(const std::string& name) const;
  /// The marker's new name, or "" when the map does not know it.
  std::string marker(const std::string& label) const;

  /// Renames a frame's subject and markers. A marker or subject the map does not know keeps its
  /// name and is reported once (a warning, and in take_unknown()).
  void apply(MarkerFrame& frame);
  /// The same for a take's labels (usolver-solve).
  void apply(std::vector<std::string>& labels);
  /// Names reported since the last call.
  std::vector<std::string> take_unknown();

  std::size_t size() const noexcept { return subjects_.size() + markers_.size(); }

 private:
  std::string rename_marker(const std::string& label, const std::string& subject);
  std::map<std::string, std::string> subjects_, markers_;  // markers_ keyed by canonical label
  std::set<std::string> reported_;
  std::vector<std::string> unknown_;
};

}  // namespace usolver
