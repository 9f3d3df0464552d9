#pragma once
// Thin RAII over POSIX sockets for the capture clients and servers: move-only descriptors,
// IPv4 addresses, and waiting on several descriptors with a timeout.
#include <netinet/in.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace usolver::capture_detail {

class SocketFd {
 public:
  SocketFd() = default;
  explicit SocketFd(int fd) noexcept : fd_(fd) {}
  SocketFd(SocketFd&& o) noexcept : fd_(o.release()) {}
  SocketFd& operator=(SocketFd&& o) noexcept;
  SocketFd(const SocketFd&) = delete;
  SocketFd& operator=(const SocketFd&) = delete;
  ~SocketFd();
  int get() const noexcept { return fd_; }
  explicit operator bool() const noexcept { return fd_ >= 0; }
  int release() noexcept {
    const int f = fd_;
    fd_ = -1;
    return f;
  }
  void reset() noexcept;

 private:
  int fd_ = -1;
};

/// "a.b.c.d" (or "localhost") and a port; throws BadInputError naming `what` otherwise.
sockaddr_in ipv4_address(const std::string& host, std::uint16_t port, const std::string& what);
std::string to_string(const sockaddr_in& a);
bool same_peer(const sockaddr_in& a, const sockaddr_in& b) noexcept;

/// A non-blocking UDP socket bound to `local` (port 0 = any); `reuse` lets several listeners share
/// a port (NatNet's data port, multicast). Throws BindError.
SocketFd udp_socket(const sockaddr_in& local, bool reuse);
/// Joins `group` on the interface with address `interface_address` (INADDR_ANY = the default).
void join_multicast(const SocketFd& s, const sockaddr_in& group, const sockaddr_in& interface_address);

/// The port a bound socket listens on (what port 0 was given).
std::uint16_t local_port(const SocketFd& s) noexcept;

/// Waits up to `timeout` for any of `fds` to be readable; returns a flag per descriptor.
std::vector<bool> wait_readable(const std::vector<int>& fds, std::chrono::milliseconds timeout);

}  // namespace usolver::capture_detail
