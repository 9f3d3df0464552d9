#include "usolver/transport/connection_guard.hpp"

#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <string>
#include <zmq.hpp>

#include "monitor_endpoint.hpp"
#include "usolver/core/clock.hpp"

namespace usolver {
namespace {

// Accepts and closes carry the connection's descriptor (a handshake's events do not).
constexpr int watched_events = ZMQ_EVENT_ACCEPTED | ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_CLOSED;

}  // namespace

struct ConnectionGuard::Impl {
  void* watched = nullptr;  // the socket's handle: its monitor is stopped before it closes
  zmq::socket_t monitor;
  int max_connections;
  std::map<int, std::uint64_t> open;  // descriptor -> when it was accepted (monotonic ns)
  std::uint64_t cut = 0;
  std::uint64_t last_warning_ns = 0;

  void take_events() {
    zmq::message_t event, address;
    while (monitor.recv(event, zmq::recv_flags::dontwait)) {
      if (!event.more() || event.size() < 6) continue;  // frame 1: event (uint16) and value (int32); frame 2: address
      (void)monitor.recv(address, zmq::recv_flags::dontwait);
      std::uint16_t id = 0;
      std::int32_t fd = 0;
      std::memcpy(&id, event.data(), 2);
      std::memcpy(&fd, static_cast<const char*>(event.data()) + 2, 4);
      if (id == ZMQ_EVENT_ACCEPTED) open[fd] = monotonic_ns();
      else open.erase(fd);
    }
  }

  // The connection to give up: the newest. One older than the handshake timeout has finished its
  // handshake (ZeroMQ drops the others), so established peers keep their place.
  std::map<int, std::uint64_t>::iterator victim() {
    return std::max_element(open.begin(), open.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  }

  void enforce() {
    int over = static_cast<int>(open.size()) - max_connections;
    if (over <= 0) return;
    for (; over > 0; --over) {
      auto it = victim();
      // ZeroMQ owns the descriptor: shutting it down (never closing it) makes its I/O thread see
      // the peer leave and close the connection itself, which the monitor then reports.
      ::shutdown(it->first, SHUT_RDWR);
      open.erase(it);
      ++cut;
    }
    const auto now = monotonic_ns();
    if (now - last_warning_ns >= 1'000'000'000) {
      last_warning_ns = now;
      spdlog::warn("more than {} connections on one socket: {} cut so far (the newest first)", max_connections, cut);
    }
  }
};

ConnectionGuard::ConnectionGuard(zmq::context_t& context, zmq::socket_t& watched, int max_connections)
    : impl_(std::make_unique<Impl>()) {
  impl_->max_connections = max_connections;
  impl_->watched = watched.handle();
  const auto at = detail::monitor_endpoint("connection-guard");
  if (zmq_socket_monitor(watched.handle(), at.c_str(), watched_events) != 0) throw zmq::error_t();
  impl_->monitor = zmq::socket_t(context, zmq::socket_type::pair);
  impl_->monitor.set(zmq::sockopt::linger, 0);
  impl_->monitor.connect(at);
}

ConnectionGuard::~ConnectionGuard() {
  // The monitor first, then its reader: a socket closed with its monitor still running would
  // hang on in ZeroMQ's reaper with its sessions open (peers never see it go).
  if (impl_ && impl_->watched) zmq_socket_monitor(impl_->watched, nullptr, 0);
}
ConnectionGuard::ConnectionGuard(ConnectionGuard&&) noexcept = default;
ConnectionGuard& ConnectionGuard::operator=(ConnectionGuard&&) noexcept = default;

void ConnectionGuard::service() noexcept {
  try {
    impl_->take_events();
    impl_->enforce();
  } catch (const zmq::error_t&) {  // the context is ending
  }
}

}  // namespace usolver
