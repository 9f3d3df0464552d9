#include "usolver/transport/zap_authenticator.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <iterator>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "usolver/core/clock.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/core/printable.hpp"
#include "usolver/core/rate_limited_log.hpp"
#include "usolver/transport/curve_keys.hpp"

namespace usolver {
namespace {

constexpr const char* zap_endpoint = "inproc://zeromq.zap.01";  // fixed by RFC 27

constexpr std::uint64_t reread_every_ns = 1'000'000'000;  // revocation takes effect within this, plus a socket's check
constexpr std::uint64_t reread_on_miss_ns = 200'000'000;

std::string part_text(const zmq::message_t& m) { return std::string(m.data<char>(), m.size()); }

}  // namespace

struct ZapAuthenticator::Impl {
  zmq::socket_t socket;
  std::string dir;
  std::vector<std::string> allowed;  // sorted Z85 public keys
  std::vector<std::string> problems;  // of the last reading, each warned about once
  std::uint64_t read_ns = 0;          // monotonic time of the last reading
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> accepted{0}, refused{0}, revocations{0};
  RateLimitedLog refusal_log;
  std::thread thread;

  // Reads the directory again; a key that was admitted and is gone counts as a revocation.
  void reread() {
    read_ns = monotonic_ns();
    std::vector<std::string> now_problems, keys;
    try {
      keys = load_allowed_curve_keys(dir, &now_problems);
    } catch (const std::exception& e) {  // the directory itself went away: nobody is admitted
      now_problems.push_back(e.what());
    }
    for (const auto& p : now_problems)
      if (std::find(problems.begin(), problems.end(), p) == problems.end())
        spdlog::warn("CURVE client keys: {} (skipped; the other keys still count)", p);
    problems = std::move(now_problems);
    std::vector<std::string> gone;
    std::set_difference(allowed.begin(), allowed.end(), keys.begin(), keys.end(), std::back_inserter(gone));
    allowed = std::move(keys);
    if (gone.empty()) return;
    for (const auto& key : gone) spdlog::warn("CURVE client key {} revoked: its sessions are cut off", key);
    ++revocations;
  }

  // A key not admitted at the last reading may have been added since: read again, at most
  // every 200 ms, so a stranger's retries cannot make the thread read files all the time.
  bool admits(const std::string& key) {
    if (std::binary_search(allowed.begin(), allowed.end(), key)) return true;
    if (monotonic_ns() - read_ns < reread_on_miss_ns) return false;
    reread();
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
      if (monotonic_ns() - read_ns >= reread_every_ns) reread();
    }
    socket.close();
  }
};

ZapAuthenticator::ZapAuthenticator(zmq::context_t& context, std::string client_keys_dir)
    : impl_(std::make_unique<Impl>()) {
  auto& i = *impl_;
  i.dir = std::move(client_keys_dir);
  std::error_code ec;
  if (!std::filesystem::is_directory(i.dir, ec)) throw BadInputError(i.dir + ": expected a directory of client *.key files");
  i.reread();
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
std::uint64_t ZapAuthenticator::revocations() const noexcept { return impl_->revocations.load(); }

}  // namespace usolver
