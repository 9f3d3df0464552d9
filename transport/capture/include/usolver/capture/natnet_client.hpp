#pragma once
// A NatNet client inside usolver-live: natnet://HOST[:PORT][?local=IP&multicast=GROUP&...].
#include <memory>
#include <optional>
#include <string>

#include "usolver/capture/capture_source.hpp"
#include "usolver/capture/natnet_subjects.hpp"

namespace usolver {

/// What a natnet:// URL says. PORT is the server's command port (1510); the query takes
///   local=IP        the interface to listen on (default: 127.0.0.1 for a loopback server, else any)
///   multicast=GROUP receive frames from a multicast group (Motive's default 239.255.42.99);
///                   without it frames come unicast, kept alive with KEEPALIVE every second
///   data_port=N     the data port frames arrive on (1511; 0 = only the command socket)
///   up=y|z          Motive's up axis (y)
///   version=X.Y     the bitstream to ask for (unicast) and read until the server says its own
struct NatNetClientOptions {
  std::string host;
  std::uint16_t command_port = 1510, data_port = 1511;
  std::string local, multicast;
  NatNetUp up = NatNetUp::y;
  std::optional<NatNetVersion> version;
};
NatNetClientOptions parse_natnet_url(const std::string& url);

/// CONNECT (again every second until SERVERINFO), REQUEST_MODELDEF (until MODELDEF, and again when
/// a frame says the models changed), KEEPALIVE in unicast; after a second of silence it counts as
/// silent and connects again, so a restarted Motive is followed.
class NatNetClient final : public CaptureSource {
 public:
  NatNetClient(const std::string& url, NatNetClientOptions options);
  ~NatNetClient() override;
  void poll(std::vector<MarkerFrame>& out, std::chrono::milliseconds timeout) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
