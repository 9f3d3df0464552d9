#pragma once
#include <cstdint>
#include <memory>

namespace zmq {
class context_t;
class socket_t;
}  // namespace zmq

namespace usolver {

/// Caps the TCP connections a listening ZeroMQ socket holds. ZeroMQ accepts every peer and has
/// no limit of its own, so idle connections before authentication could take every descriptor
/// (then it spins on accept and serves nobody). A monitor reports accepts, handshakes and closes;
/// past `max_connections`, the connection that has waited longest without finishing its handshake
/// (else the newest) is shut down, so admitted peers keep their place. Attach it before the socket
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
  int open_connections() const noexcept;  ///< accepted and not yet closed, as last serviced
  std::uint64_t cut() const noexcept;     ///< connections shut down for the cap so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
