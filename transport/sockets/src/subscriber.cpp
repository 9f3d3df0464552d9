#include "usolver/transport/subscriber.hpp"

#include <zmq.hpp>

#include "usolver/core/clock.hpp"
#include "usolver/core/errors.hpp"

namespace usolver {

struct Subscriber::Impl {
  zmq::socket_t socket;
  zmq::message_t part;
};

Subscriber::Subscriber(zmq::context_t& context, const std::string& endpoint,
                       const std::vector<std::string>& topic_prefixes)
    : impl_(std::make_unique<Impl>(Impl{zmq::socket_t(context, zmq::socket_type::sub), {}})) {
  auto& s = impl_->socket;
  s.set(zmq::sockopt::linger, 0);
  s.set(zmq::sockopt::rcvhwm, 100000);  // a deep receive buffer: the reader, not ZeroMQ, decides what to skip
  s.set(zmq::sockopt::reconnect_ivl, 50);
  for (const auto& prefix : topic_prefixes) s.set(zmq::sockopt::subscribe, prefix);
  try {
    s.connect(endpoint);
  } catch (const zmq::error_t& e) {
    throw BindError("cannot connect to " + endpoint + ": " + e.what());
  }
}

Subscriber::~Subscriber() = default;
Subscriber::Subscriber(Subscriber&&) noexcept = default;
Subscriber& Subscriber::operator=(Subscriber&&) noexcept = default;

bool Subscriber::receive(ReceivedMessage& out, std::chrono::milliseconds timeout) {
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

void Subscriber::resubscribe(const std::string& prefix) { impl_->socket.set(zmq::sockopt::subscribe, prefix); }

}  // namespace usolver
