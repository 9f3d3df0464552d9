#pragma once
// The motion manifest and its subject-disjoint train / validation / test splits.
#include <string>
#include <vector>

namespace usolver::motion {

struct ManifestEntry {
  std::string amc, asf;   ///< paths relative to the data folder (../shared/data)
  std::string subject, take;
  int frames = 0;
  double fps = 120;
  double seconds = 0;
  std::string source, license, note;
};

/// Reads motion/manifest.csv; throws BadInputError naming file, line and the bad field.
std::vector<ManifestEntry> read_manifest(const std::string& path);

enum class Split { train, validation, test };
const char* to_string(Split s);
/// "train", "validation" or "test"; throws std::invalid_argument otherwise.
Split split_from_string(const std::string& name);

struct DataSplit {
  std::vector<std::string> subjects[3];  ///< indexed by Split
  /// The split of a subject; throws BadInputError when the split file does not assign it.
  Split of(const std::string& subject) const;
};

/// Loads a split file (solver/profiles/splits.json); throws BadInputError when a subject is in
/// two splits.
DataSplit load_data_split(const std::string& path);
std::string default_data_split_path();

}  // namespace usolver::motion
