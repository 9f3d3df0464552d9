#include "usolver/transport/publisher.hpp"

#include <zmq.hpp>

#include "usolver/core/errors.hpp"

namespace usolver {

struct Publisher::Impl {
  zmq::socket_t socket;
  std::string endpoint;
};

Publisher::Publisher(zmq::context_t& context, const std::string& endpoint, const SocketSecurity& security, Attach attach)
    : impl_(std::make_unique<Impl>(Impl{zmq::socket_t(context, zmq::socket_type::xpub), endpoint})) {
  auto& s = impl_->socket;
  s.set(zmq::sockopt::linger, 1000);  // ms to flush on close, then give up: never hang shutdown
  s.set(zmq::sockopt::sndhwm, 4096);  // messages per subscriber before drops (~17 s at 240 Hz)
  s.set(zmq::sockopt::xpub_verbose, 1);  // every subscribe reaches us, so each joiner is greeted
  apply_security(s, security);
  try {
    if (attach == Attach::bind)
      s.bind(endpoint);
    else
      s.connect(endpoint);
    if (attach == Attach::bind) impl_->endpoint = s.get(zmq::sockopt::last_endpoint);  // the port a "*" picked
  } catch (const zmq::error_t& e) {
    throw BindError(std::string(attach == Attach::bind ? "cannot bind " : "cannot connect to ") + endpoint + ": " + e.what());
  }
}

Publisher::~Publisher() = default;
Publisher::Publisher(Publisher&&) noexcept = default;
Publisher& Publisher::operator=(Publisher&&) noexcept = default;

bool Publisher::send(std::string_view topic, ByteView payload) noexcept {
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
