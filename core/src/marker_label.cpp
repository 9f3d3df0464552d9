#include "usolver/core/marker_label.hpp"

#include <cctype>

namespace usolver {

std::string_view strip_subject_prefix(std::string_view label) noexcept {
  const auto colon = label.rfind(':');
  return colon == std::string_view::npos ? label : label.substr(colon + 1);
}

std::string canonical_marker_label(std::string_view label) {
  std::string out(strip_subject_prefix(label));
  for (auto& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace usolver
