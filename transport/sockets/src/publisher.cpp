#include "usolver/transport/publisher.hpp"

#include <chrono>
#include <zmq.hpp>

#include "usolver/core/errors.hpp"
#include "usolver/transport/bind_endpoint.hpp"
#include "usolver/transport/connection_guard.hpp"
#include "usolver/transport/peer_limits.hpp"

namespace usolver {

struct Publisher::Impl {
  zmq::context_t& context;
  SocketSecurity security;
  Attach attach;
  std::string endpoint;
  zmq::socket_t socket;
  std::unique_ptr<ConnectionGuard> guard;  // a bound TCP socket's cap on connections

  // A bind is retried for `bind_retry`: the endpoint of a socket just closed (reopen).
  void make(std::chrono::milliseconds bind_retry) {
    guard.reset();  // before the socket it watches goes
    socket = zmq::socket_t(context, zmq::socket_type::xpub);
    auto& s = socket;
    s.set(zmq::sockopt::linger, 1000);  // ms to flush on close, then give up: never hang shutdown
    s.set(zmq::sockopt::sndhwm, 4096);  // messages per subscriber before drops (~17 s at 240 Hz)
    s.set(zmq::sockopt::xpub_verbose, 1);  // every subscribe reaches us, so each joiner is greeted
    s.set(zmq::sockopt::maxmsgsize, max_subscription_bytes);
    s.set(zmq::sockopt::handshake_ivl, handshake_timeout_ms);
    // A worker behind a proxy: while the proxy is away nothing is queued for it, so no burst of
    // old poses follows its return.
    if (attach == Attach::connect) s.set(zmq::sockopt::immediate, 1);
    apply_security(s, security);
    if (attach == Attach::connect) {
      s.connect(endpoint);
      return;
    }
    if (endpoint.rfind("tcp://", 0) == 0) guard = std::make_unique<ConnectionGuard>(context, s, max_connections_per_socket);
    bind_endpoint(s, endpoint, bind_retry);
    endpoint = s.get(zmq::sockopt::last_endpoint);  // the port a "*" picked
  }
};

Publisher::Publisher(zmq::context_t& context, const std::string& endpoint, const SocketSecurity& security, Attach attach)
    : impl_(std::make_unique<Impl>(Impl{context, security, attach, endpoint, {}, nullptr})) {
  try {
    impl_->make({});
  } catch (const zmq::error_t& e) {
    throw BindError(std::string(attach == Attach::bind ? "cannot bind " : "cannot connect to ") + endpoint + ": " + e.what());
  }
}

void Publisher::reopen() {
  auto& i = *impl_;
  i.guard.reset();
  i.socket.set(zmq::sockopt::linger, 0);
  i.socket.close();
  i.make(std::chrono::seconds(2));
}

Publisher::~Publisher() = default;
Publisher::Publisher(Publisher&&) noexcept = default;
Publisher& Publisher::operator=(Publisher&&) noexcept = default;

bool Publisher::send(std::string_view topic, ByteView payload) noexcept {
  if (impl_->guard) impl_->guard->service();
  try {
    auto& s = impl_->socket;
    if (!s.send(zmq::const_buffer(topic.data(), topic.size()),
                zmq::send_flags::sndmore | zmq::send_flags::dontwait))
      return false;
    return s.send(zmq::const_buffer(payload.data, payload.size), zmq::send_flags::dontwait)
        .has_value();
  } catch (const zmq::error_t&) {
    return false;
  }
}

int Publisher::take_new_subscriptions() noexcept {
  if (impl_->guard) impl_->guard->service();
  int count = 0;
  try {
    zmq::message_t m;
    while (impl_->socket.recv(m, zmq::recv_flags::dontwait))
      if (m.size() > 0 && m.data<unsigned char>()[0] == 1) ++count;  // 1 = subscribe, 0 = leave
  } catch (const zmq::error_t&) {
  }
  return count;
}

const std::string& Publisher::endpoint() const noexcept { return impl_->endpoint; }

}  // namespace usolver
