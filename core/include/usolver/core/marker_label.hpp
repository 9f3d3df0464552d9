#pragma once
// One rule for marker labels, live (MarkerMapper) and offline (MarkerTrajectories::find).
#include <string>
#include <string_view>

namespace usolver {

/// A label without its subject prefix: everything after the last ':' ("Bastian:LFHD" -> "LFHD",
/// "A:B:LFHD" -> "LFHD", "*0" -> "*0").
std::string_view strip_subject_prefix(std::string_view label) noexcept;

/// The name labels are matched by: the prefix stripped, upper-cased ("male:lfhd" -> "LFHD").
std::string canonical_marker_label(std::string_view label);

}  // namespace usolver
