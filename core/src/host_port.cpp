#include "usolver/core/host_port.hpp"

#include <charconv>

#include "usolver/core/errors.hpp"

namespace usolver {

HostPort parse_host_port(std::string_view text, const std::string& what) {
  HostPort out;
  if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    const auto port = text.substr(colon + 1);
    int p = 0;
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), p);
    if (ec != std::errc() || end != port.data() + port.size() || p < 1 || p > 65535)
      throw BadInputError(what + ": expected a port from 1 to 65535, got '" + std::string(port) + "'");
    out.port = static_cast<std::uint16_t>(p);
    text = text.substr(0, colon);
  }
  if (text.empty()) throw BadInputError(what + ": no host (for this machine, 127.0.0.1)");
  out.host = std::string(text);
  return out;
}

}  // namespace usolver
