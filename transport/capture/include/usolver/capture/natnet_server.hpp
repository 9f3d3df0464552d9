#pragma once
// A NatNet server: what usolver-replay --serve natnet runs, so NatNet receivers (usolver-live's
// included) work without Motive. Unicast to each client that sends CONNECT, from the command port.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "usolver/capture/natnet_subjects.hpp"

namespace usolver {

struct NatNetServerOptions {
  std::string bind = "127.0.0.1";  ///< loopback unless told otherwise
  std::uint16_t port = 1510;       ///< the command port; frames go out from it
  NatNetVersion version{4, 1};     ///< each client's bitstream until it asks for another ("Bitstream,X.Y")
  NatNetUp up = NatNetUp::y;
};

/// Each subject is a marker set and a rigid body of the same name (so labeled markers can name
/// their asset); a missing marker is zeros in the marker set and absent from the labeled markers,
/// as Motive sends an occluded one. Clients that stop sending KEEPALIVE for 10 s are dropped.
class NatNetServer {
 public:
  explicit NatNetServer(NatNetServerOptions options);  ///< binds; throws BindError
  ~NatNetServer();
  NatNetServer(const NatNetServer&) = delete;
  NatNetServer& operator=(const NatNetServer&) = delete;

  /// The subjects and their markers (names as sent, without "subject:" prefixes). Clients are told
  /// of a change by the frames' "models changed" flag, until they ask for the model again.
  void set_subjects(const std::vector<std::pair<std::string, std::vector<std::string>>>& subjects);
  /// Answers what clients sent, waiting up to `wait` for it.
  void serve(std::chrono::milliseconds wait);
  /// One capture frame: every subject's MarkerFrame of it (p_WM in mm), to every client.
  void send_frame(const std::vector<MarkerFrame>& subjects, double timestamp_s);

  std::size_t clients() const noexcept;
  /// Clients that have the model definition: every frame sent from now on is one they can name.
  std::size_t ready_clients() const noexcept;
  std::uint16_t port() const noexcept;  ///< the bound command port (useful with port 0)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
