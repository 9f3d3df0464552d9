#include "usolver/capture/capture_url.hpp"

#include "usolver/core/errors.hpp"
#include "usolver/core/host_port.hpp"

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
  auto [host, port] = parse_host_port(rest, "'" + url + "'");
  u.host = std::move(host);
  u.port = port;
  return u;
}

}  // namespace usolver
