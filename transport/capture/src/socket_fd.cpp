#include "socket_fd.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "usolver/core/errors.hpp"

namespace usolver::capture_detail {

SocketFd& SocketFd::operator=(SocketFd&& o) noexcept {
  if (this != &o) {
    reset();
    fd_ = o.release();
  }
  return *this;
}
SocketFd::~SocketFd() { reset(); }
void SocketFd::reset() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

sockaddr_in ipv4_address(const std::string& host, std::uint16_t port, const std::string& what) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  const std::string h = host == "localhost" ? "127.0.0.1" : host;
  if (inet_pton(AF_INET, h.c_str(), &a.sin_addr) != 1)
    throw BadInputError(what + ": expected an IPv4 address such as 127.0.0.1, got '" + host + "'");
  return a;
}

std::string to_string(const sockaddr_in& a) {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(a.sin_port));
}

bool same_peer(const sockaddr_in& a, const sockaddr_in& b) noexcept {
  return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

SocketFd udp_socket(const sockaddr_in& local, bool reuse) {
  SocketFd s(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!s) throw BindError(std::string("cannot make a UDP socket: ") + std::strerror(errno));
  const int one = 1;
  if (reuse) {
    ::setsockopt(s.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    ::setsockopt(s.get(), SOL_SOCKET, SO_REUSEPORT, &one, sizeof one);
  }
  const int buffer = 4 << 20;  // a burst of frames waits in the kernel, not on the wire
  ::setsockopt(s.get(), SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  if (::bind(s.get(), reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0)
    throw BindError("cannot bind UDP " + to_string(local) + ": " + std::strerror(errno));
  return s;
}

void join_multicast(const SocketFd& s, const sockaddr_in& group, const sockaddr_in& interface_address) {
  ip_mreq m{};
  m.imr_multiaddr = group.sin_addr;
  m.imr_interface = interface_address.sin_addr;
  if (::setsockopt(s.get(), IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0)
    throw BindError("cannot join multicast group " + to_string(group) + ": " + std::strerror(errno));
}

std::uint16_t local_port(const SocketFd& s) noexcept {
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (::getsockname(s.get(), reinterpret_cast<sockaddr*>(&bound), &len) != 0) return 0;
  return ntohs(bound.sin_port);
}

std::vector<bool> wait_readable(const std::vector<int>& fds, std::chrono::milliseconds timeout) {
  std::vector<pollfd> p;
  for (const int fd : fds) p.push_back({fd, POLLIN, 0});
  std::vector<bool> ready(fds.size(), false);
  if (::poll(p.data(), p.size(), static_cast<int>(timeout.count())) <= 0) return ready;
  for (std::size_t i = 0; i < p.size(); ++i) ready[i] = (p[i].revents & (POLLIN | POLLERR | POLLHUP)) != 0;
  return ready;
}

}  // namespace usolver::capture_detail
