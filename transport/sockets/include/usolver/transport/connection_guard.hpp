#pragma once
#include <memory>

namespace zmq {
class context_t;
class socket_t;
}  // namespace zmq

namespace usolver {

/// Caps the TCP connections a listening ZeroMQ socket holds. ZeroMQ accepts every peer and has
/// no limit of its own, so idle connections before authentication could take every descriptor
/// (then it spins on accept and serves nobody). A monitor reports accepts and closes; past
/// `max_connections` the newest connections are shut down. With ZMQ_HANDSHAKE_IVL set, one older
/// than that has authenticated, so established peers keep their place. Attach it before the socket
/// binds, and destroy it before the socket closes. Owned by one thread, which calls service() often; that thread need not own the socket.
/// Move-only.
class ConnectionGuard {
 public:
  ConnectionGuard(zmq::context_t& context, zmq::socket_t& watched, int max_connections);
  ~ConnectionGuard();
  ConnectionGuard(ConnectionGuard&&) noexcept;
  ConnectionGuard& operator=(ConnectionGuard&&) noexcept;

  /// Takes the monitor's events and cuts connections past the cap; never blocks or throws.
  void service() noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
