#pragma once
// Untrusted text (a topic, a label or a parameter name read from a file) made safe for a log line.
#include <string>
#include <string_view>

namespace usolver {

/// `text` with every byte outside printable ASCII written as \xNN, cut to `max_bytes` ("..." after).
std::string printable(std::string_view text, std::size_t max_bytes = 80);

}  // namespace usolver
