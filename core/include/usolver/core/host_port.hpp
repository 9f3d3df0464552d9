#pragma once
// "HOST[:PORT]" as the tools and capture URLs take it.
#include <cstdint>
#include <string>
#include <string_view>

namespace usolver {

struct HostPort {
  std::string host;
  std::uint16_t port = 0;  ///< 0 when the text names none
};

/// Splits "HOST[:PORT]" at its last ':'. Throws BadInputError "WHAT: expected a port from 1 to
/// 65535, got 'P'" or "WHAT: no host (for this machine, 127.0.0.1)".
HostPort parse_host_port(std::string_view text, const std::string& what);

}  // namespace usolver
