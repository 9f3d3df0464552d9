#include "usolver/capture/capture_url.hpp"

#include "usolver/core/errors.hpp"

namespace usolver {

CaptureUrl parse_capture_url(const std::string& url) {
  CaptureUrl u;
  const auto sep = url.find("://");
  if (sep == std::string::npos || sep == 0) throw BadInputError("'" + url + "': expected SCHEME://HOST[:PORT][?key=value&...]");
  u.scheme = url.substr(0, sep);
  std::string rest = url.substr(sep + 3);
  if (const auto q = rest.find('?'); q != std::string::npos) {
    std::string query = rest.substr(q + 1);
    rest.resize(q);
    for (std::size_t at = 0; at <= query.size();) {
      const auto amp = std::min(query.find('&', at), query.size());
      const std::string item = query.substr(at, amp - at);
      const auto eq = item.find('=');
      if (eq == std::string::npos || eq == 0)
        throw BadInputError("'" + url + "': expected key=value in the query, got '" + item + "'");
      u.query[item.substr(0, eq)] = item.substr(eq + 1);
      at = amp + 1;
    }
  }
  if (const auto colon = rest.rfind(':'); colon != std::string::npos) {
    const std::string port = rest.substr(colon + 1);
    rest.resize(colon);
    try {
      std::size_t used = 0;
      const int p = std::stoi(port, &used);
      if (used != port.size() || p < 1 || p > 65535) throw std::out_of_range(port);
      u.port = static_cast<std::uint16_t>(p);
    } catch (const std::exception&) {
      throw BadInputError("'" + url + "': expected a port from 1 to 65535, got '" + port + "'");
    }
  }
  if (rest.empty()) throw BadInputError("'" + url + "': no host (for this machine, 127.0.0.1)");
  u.host = rest;
  return u;
}

}  // namespace usolver
