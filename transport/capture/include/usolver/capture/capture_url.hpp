#pragma once
// scheme://HOST[:PORT][?key=value&...] as the capture sources take them.
#include <cstdint>
#include <map>
#include <string>

namespace usolver {

struct CaptureUrl {
  std::string scheme, host;
  std::uint16_t port = 0;  ///< 0 when the URL names none
  std::map<std::string, std::string> query;
};

/// Throws BadInputError saying what is wrong (no scheme, a bad port, a query item without '=').
CaptureUrl parse_capture_url(const std::string& url);

}  // namespace usolver
