#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "usolver/transport/socket_security.hpp"
#include "usolver/wire/byte_view.hpp"

namespace zmq {
class context_t;
}

namespace usolver {

/// One received message; its bytes live until the next receive into the same object.
struct ReceivedMessage {
  std::string topic;
  std::vector<std::uint8_t> payload;
  std::uint64_t receive_time_ns = 0;  ///< wall clock when it was taken off the socket
  int parts = 0;                      ///< ZeroMQ message parts it came in (ours: 2, topic and payload)
  ByteView bytes() const noexcept { return {payload.data(), payload.size()}; }
};

/// A connected ZeroMQ SUB socket. Move-only; owned by one thread. A peer that declares a message
/// of more than max_data_message_bytes is disconnected before anything is allocated for it.
class Subscriber {
 public:
  /// Connects to `endpoint` and subscribes to each topic prefix ("" = everything). Connecting
  /// never fails on an absent peer (ZeroMQ retries); a malformed endpoint throws BindError.
  Subscriber(zmq::context_t& context, const std::string& endpoint,
             const std::vector<std::string>& topic_prefixes = {""}, const SocketSecurity& security = {});
  ~Subscriber();
  Subscriber(Subscriber&&) noexcept;
  Subscriber& operator=(Subscriber&&) noexcept;

  /// Waits up to `timeout` for a message; false on timeout (an expected non-event, not an error).
  /// A message that is not [topic, payload] is returned with an empty topic.
  bool receive(ReceivedMessage& out, std::chrono::milliseconds timeout);
  /// Subscribes to `prefix` again; a usolver publisher (XPUB, verbose) answers a subscription to
  /// skeleton topics with the current SkeletonDefinitions.
  void resubscribe(const std::string& prefix);
  /// Closes the socket and connects a new one (the same prefixes): how a CURVE server cuts off a
  /// publisher whose key was revoked (its next handshake is refused; an admitted one is back at once).
  void reconnect();
  /// CURVE handshakes the peer refused (or this side refused), so far. ZeroMQ never retries one;
  /// this socket is made again a second after each, so a key admitted later gets through.
  std::uint64_t refused_handshakes() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
