#include "usolver/transport/zap_authenticator.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "usolver/core/errors.hpp"
#include "usolver/core/printable.hpp"
#include "usolver/core/rate_limited_log.hpp"
#include "usolver/transport/curve_keys.hpp"

namespace usolver {
namespace {

constexpr const char* zap_endpoint = "inproc://zeromq.zap.01";  // fixed by RFC 27

std::string part_text(const zmq::message_t& m) { return std::string(m.data<char>(), m.size()); }

}  // namespace

struct ZapAuthenticator::Impl {
  zmq::socket_t socket;
  std::string dir;
  std::vector<std::string> allowed;  // sorted Z85 public keys
  std::filesystem::file_time_type dir_modified;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> accepted{0}, refused{0};
  RateLimitedLog refusal_log;
  std::thread thread;

  // A key in a file added since the last reading is found at once: the directory is read again
  // when its modification time moved, so a stranger's retries cost a stat each, not a rescan.
  bool admits(const std::string& key) {
    if (std::binary_search(allowed.begin(), allowed.end(), key)) return true;
    std::error_code ec;
    const auto modified = std::filesystem::last_write_time(dir, ec);
    if (ec || modified == dir_modified) return false;
    dir_modified = modified;
    try {
      allowed = load_allowed_curve_keys(dir);
    } catch (const std::exception& e) {
      refusal_log.warn(std::string("CURVE client keys: ") + e.what() + " (keeping the keys read before)");
    }
    return std::binary_search(allowed.begin(), allowed.end(), key);
  }

  // One request: version, request id, domain, address, routing id, mechanism, credentials.
  void answer() {
    std::vector<zmq::message_t> parts;
    do {
      parts.emplace_back();
      if (!socket.recv(parts.back(), zmq::recv_flags::dontwait)) return;
    } while (parts.back().more());
    std::string status = "400", text = "malformed ZAP request", user;
    if (parts.size() >= 6) {
      const std::string address = part_text(parts[3]), mechanism = part_text(parts[5]);
      if (mechanism == "CURVE" && parts.size() == 7 && parts[6].size() == 32) {
        char z85[41];
        zmq_z85_encode(z85, parts[6].data<std::uint8_t>(), 32);
        if (admits(z85)) {
          status = "200", text = "OK", user = z85;
        } else {
          text = "client key not admitted";
          refusal_log.warn("refused a CURVE client from " + printable(address) + ": its key " + z85 + " is in no *.key file of " + dir);
        }
      } else {
        text = "CURVE required";
        refusal_log.warn("refused a " + printable(mechanism) + " peer from " + printable(address) + ": CURVE is required");
      }
    }
    ++(status == "200" ? accepted : refused);
    const std::string version = "1.0", none;
    socket.send(zmq::buffer(version), zmq::send_flags::sndmore);
    socket.send(parts.size() > 1 ? zmq::buffer(parts[1].data(), parts[1].size()) : zmq::buffer(none), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(status), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(text), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(user), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(none), zmq::send_flags::none);
  }

  void run() {
    while (!stop.load(std::memory_order_relaxed)) {
      zmq::pollitem_t item{static_cast<void*>(socket), 0, ZMQ_POLLIN, 0};
      if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) > 0) answer();
    }
    socket.close();
  }
};

ZapAuthenticator::ZapAuthenticator(zmq::context_t& context, std::string client_keys_dir)
    : impl_(std::make_unique<Impl>()) {
  auto& i = *impl_;
  i.dir = std::move(client_keys_dir);
  std::error_code ec;
  i.dir_modified = std::filesystem::last_write_time(i.dir, ec);
  i.allowed = load_allowed_curve_keys(i.dir);
  i.socket = zmq::socket_t(context, zmq::socket_type::rep);
  i.socket.set(zmq::sockopt::linger, 0);
  try {
    i.socket.bind(zap_endpoint);
  } catch (const zmq::error_t& e) {
    throw BindError(std::string("cannot start CURVE authentication (") + zap_endpoint + "): " + e.what());
  }
  i.thread = std::thread([&i] {
    try {
      i.run();
    } catch (const zmq::error_t&) {  // the context is ending: nobody is left to authenticate
    }
  });
}

ZapAuthenticator::~ZapAuthenticator() {
  if (!impl_) return;
  impl_->stop = true;
  impl_->thread.join();
}
ZapAuthenticator::ZapAuthenticator(ZapAuthenticator&&) noexcept = default;
ZapAuthenticator& ZapAuthenticator::operator=(ZapAuthenticator&& other) noexcept {
  if (this != &other) {
    ZapAuthenticator gone(std::move(*this));
    impl_ = std::move(other.impl_);
  }
  return *this;
}

std::uint64_t ZapAuthenticator::accepted() const noexcept { return impl_->accepted.load(); }
std::uint64_t ZapAuthenticator::refused() const noexcept { return impl_->refused.load(); }

}  // namespace usolver
