#pragma once
#include <memory>
#include <string>
#include <string_view>

#include "usolver/transport/socket_security.hpp"
#include "usolver/wire/byte_view.hpp"

namespace zmq {
class context_t;
}

namespace usolver {

/// A bound ZeroMQ XPUB socket sending [topic, payload] messages. Move-only; owned by one thread.
/// XPUB (rather than PUB) lets the owner see subscribers arrive, to resend state to late joiners.
/// What it reads from a peer (subscriptions) is capped at max_subscription_bytes a message; a
/// bound TCP one holds at most max_connections_per_socket connections (ConnectionGuard, serviced
/// on send and take_new_subscriptions), each given handshake_timeout_ms to authenticate.
class Publisher {
 public:
  /// How it reaches its subscribers: it binds the endpoint they connect to, or (behind a proxy's
  /// XSUB, for sharded workers) connects to it.
  enum class Attach { bind, connect };
  /// Binds or connects `endpoint` (tcp://, ipc://, inproc://); throws BindError naming it on failure.
  Publisher(zmq::context_t& context, const std::string& endpoint, const SocketSecurity& security = {},
            Attach attach = Attach::bind);
  ~Publisher();
  Publisher(Publisher&&) noexcept;
  Publisher& operator=(Publisher&&) noexcept;

  /// Sends without blocking; false if ZeroMQ refused (e.g. every subscriber is full).
  bool send(std::string_view topic, ByteView payload) noexcept;
  /// Number of subscribe requests that arrived since the last call; never blocks.
  int take_new_subscriptions() noexcept;
  /// Closes the socket and makes it again on the same endpoint (the port a "*" picked): every
  /// subscriber's session ends and the ones still admitted reconnect, authenticated again (how a
  /// CURVE server cuts off a revoked key). Throws BindError when the endpoint cannot be had back
  /// within 2 s.
  void reopen();
  /// The endpoint as bound (a "tcp://host:*" wildcard resolved to its port) or connected.
  const std::string& endpoint() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
