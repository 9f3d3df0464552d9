#include "usolver/transport/subscriber.hpp"

#include <algorithm>
#include <atomic>
#include <zmq.hpp>

#include "usolver/core/clock.hpp"
#include "usolver/core/errors.hpp"
#include "monitor_endpoint.hpp"
#include "usolver/transport/peer_limits.hpp"

namespace usolver {
namespace {

constexpr std::uint64_t handshake_retry_ns = 1'000'000'000;  // after a refused handshake
constexpr int handshake_failures = ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                                   ZMQ_EVENT_HANDSHAKE_FAILED_AUTH;

}  // namespace

// Under CURVE, ZeroMQ ends a connection whose handshake was refused and never retries it, so a
// wrong key once (or a stranger on the endpoint) would leave the socket deaf for good. A monitor
// reports the refusal; the socket is made again a second later.
struct Subscriber::Impl {
  zmq::context_t& context;
  std::string endpoint;
  std::vector<std::string> prefixes;
  SocketSecurity security;
  zmq::socket_t socket, monitor;
  zmq::message_t part;
  std::uint64_t rebuild_at_ns = 0;  // 0: none due
  std::uint64_t refused = 0;

  void make() {
    socket = zmq::socket_t(context, zmq::socket_type::sub);
    socket.set(zmq::sockopt::linger, 0);
    socket.set(zmq::sockopt::rcvhwm, 100000);  // a deep receive buffer: the reader, not ZeroMQ, decides what to skip
    socket.set(zmq::sockopt::reconnect_ivl, 50);
    socket.set(zmq::sockopt::maxmsgsize, max_data_message_bytes);
    socket.set(zmq::sockopt::handshake_ivl, handshake_timeout_ms);
    for (const auto& prefix : prefixes) socket.set(zmq::sockopt::subscribe, prefix);
    apply_security(socket, security);
    if (security.role != SocketSecurity::Role::none) {
      const auto at = detail::monitor_endpoint("subscriber");
      if (zmq_socket_monitor(socket.handle(), at.c_str(), handshake_failures) != 0) throw zmq::error_t();
      monitor = zmq::socket_t(context, zmq::socket_type::pair);
      monitor.set(zmq::sockopt::linger, 0);
      monitor.connect(at);
    }
    try {
      socket.connect(endpoint);
    } catch (const zmq::error_t& e) {
      throw BindError("cannot connect to " + endpoint + ": " + e.what());
    }
  }

  void check_handshakes() {
    if (!monitor) return;
    zmq::message_t event;
    while (monitor.recv(event, zmq::recv_flags::dontwait)) {
      if (!event.more()) continue;  // frame 1 is the event, frame 2 the peer's address
      (void)monitor.recv(event);
      ++refused;
      if (!rebuild_at_ns) rebuild_at_ns = monotonic_ns() + handshake_retry_ns;
    }
    if (rebuild_at_ns && monotonic_ns() >= rebuild_at_ns) {
      rebuild_at_ns = 0;
      remake();
    }
  }

  void remake() {
    stop_monitor();
    socket.close();
    make();
  }

  // The monitor stopped, then its reader closed, before the socket they watch goes.
  void stop_monitor() {
    if (!monitor) return;
    zmq_socket_monitor(socket.handle(), nullptr, 0);
    monitor.close();
  }
};

Subscriber::Subscriber(zmq::context_t& context, const std::string& endpoint,
                       const std::vector<std::string>& topic_prefixes, const SocketSecurity& security)
    : impl_(std::make_unique<Impl>(Impl{context, endpoint, topic_prefixes, security, {}, {}, {}})) {
  impl_->make();
}

Subscriber::~Subscriber() {
  if (impl_) impl_->stop_monitor();
}
Subscriber::Subscriber(Subscriber&&) noexcept = default;
Subscriber& Subscriber::operator=(Subscriber&&) noexcept = default;

bool Subscriber::receive(ReceivedMessage& out, std::chrono::milliseconds timeout) {
  impl_->check_handshakes();
  auto& s = impl_->socket;
  zmq::pollitem_t item{static_cast<void*>(s), 0, ZMQ_POLLIN, 0};
  if (zmq::poll(&item, 1, timeout) == 0) return false;
  auto& part = impl_->part;
  if (!s.recv(part, zmq::recv_flags::dontwait)) return false;
  out.receive_time_ns = wall_clock_ns();
  out.parts = 1;
  if (!part.more()) {  // a single-part message: not ours; hand it on for the reader to reject
    out.topic.clear();
    out.payload.assign(part.data<std::uint8_t>(), part.data<std::uint8_t>() + part.size());
    return true;
  }
  out.topic.assign(part.data<char>(), part.size());
  (void)s.recv(part);  // ZeroMQ delivers multipart messages atomically
  ++out.parts;
  out.payload.assign(part.data<std::uint8_t>(), part.data<std::uint8_t>() + part.size());
  while (part.more()) {  // counted, for the reader to reject
    (void)s.recv(part);
    ++out.parts;
  }
  return true;
}

void Subscriber::reconnect() { impl_->remake(); }

void Subscriber::resubscribe(const std::string& prefix) {
  impl_->socket.set(zmq::sockopt::subscribe, prefix);
  auto& p = impl_->prefixes;
  if (std::find(p.begin(), p.end(), prefix) == p.end()) p.push_back(prefix);  // kept for a rebuilt socket
}

std::uint64_t Subscriber::refused_handshakes() const noexcept { return impl_->refused; }

}  // namespace usolver
