// usolver-proxy: one endpoint for receivers in front of sharded usolver-live workers, on
// ZeroMQ's own XSUB/XPUB proxy. Workers connect to --workers (usolver-live --shard I/N
// --out-connect --out ENDPOINT); receivers subscribe to --out as they would to one usolver-live.
#include <spdlog/spdlog.h>

#include <csignal>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <thread>
#include <zmq.hpp>

#include "usolver/core/clock.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/tools/curve_flags.hpp"
#include "usolver/tools/stop_flags.hpp"
#include "usolver/tools/tool_main.hpp"
#include "usolver/transport/bind_endpoint.hpp"
#include "usolver/transport/connection_guard.hpp"
#include "usolver/transport/peer_limits.hpp"
#include "usolver/transport/socket_security.hpp"
#include "usolver/transport/zap_authenticator.hpp"

namespace {

using namespace usolver;

constexpr const char* control_endpoint = "inproc://usolver-proxy-control";

// A listening socket and, on TCP, the cap on its connections (attached before it binds;
// destroyed before it, as members go in reverse order).
struct Listening {
  zmq::socket_t socket;
  std::unique_ptr<ConnectionGuard> guard;
};

std::unique_ptr<ConnectionGuard> guard_for(zmq::context_t& context, zmq::socket_t& s, const std::string& endpoint) {
  if (endpoint.rfind("tcp://", 0) != 0) return nullptr;
  return std::make_unique<ConnectionGuard>(context, s, max_connections_per_socket);
}

// Options are set before binding: a listener hands its accepted connections the options it had then.
zmq::socket_t bound(zmq::context_t& context, zmq::socket_type type, const std::string& endpoint, int receive_hwm = 1000,
                    std::unique_ptr<ConnectionGuard>* guard = nullptr) {
  zmq::socket_t s(context, type);
  s.set(zmq::sockopt::linger, 0);
  s.set(zmq::sockopt::rcvhwm, receive_hwm);
  s.set(zmq::sockopt::maxmsgsize, max_data_message_bytes);
  s.set(zmq::sockopt::handshake_ivl, handshake_timeout_ms);
  if (guard) *guard = guard_for(context, s, endpoint);
  bind_endpoint(s, endpoint);
  return s;
}

// Until a signal, the duration or a revoked receiver key, then asks the proxy for its
// statistics and ends it; true when it ended for a revocation (the proxy runs again on a remade
// receivers' socket). Owns its end of the control pair. The 8 statistics are ZeroMQ's: messages
// and bytes in and out of the workers' side, then of the receivers' side; added to `statistics`.
bool steer(zmq::context_t& context, std::uint64_t start_ns, double duration_s, const ZapAuthenticator* authenticator,
           std::vector<ConnectionGuard*> guards, std::vector<std::uint64_t>& statistics) {
  zmq::socket_t control(context, zmq::socket_type::pair);
  control.set(zmq::sockopt::linger, 0);
  control.set(zmq::sockopt::rcvtimeo, 1000);
  control.connect(control_endpoint);
  const auto revocations = [&] { return authenticator ? authenticator->revocations() : 0; };
  const std::uint64_t revoked_before = revocations();
  while (!stop_requested() && (duration_s <= 0 || static_cast<double>(monotonic_ns() - start_ns) / 1e9 < duration_s) &&
         revocations() == revoked_before) {
    for (auto* g : guards)
      if (g) g->service();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const bool revoked = revocations() != revoked_before && !stop_requested();
  control.send(zmq::str_buffer("STATISTICS"), zmq::send_flags::dontwait);
  zmq::message_t part;
  std::size_t i = 0;
  do {
    if (!control.recv(part)) break;  // the proxy already ended (a signal interrupted it)
    if (part.size() == sizeof(std::uint64_t)) {
      if (statistics.size() <= i) statistics.push_back(0);
      statistics[i++] += *part.data<std::uint64_t>();
    }
  } while (part.more());
  control.send(zmq::str_buffer("TERMINATE"), zmq::send_flags::dontwait);
  return revoked;
}

// The receivers' side: an XPUB that reads only subscriptions (capped in size), a CURVE server
// when asked.
Listening receivers_socket(zmq::context_t& context, const std::string& endpoint, const SocketSecurity& security) {
  zmq::socket_t s(context, zmq::socket_type::xpub);
  s.set(zmq::sockopt::linger, 0);
  s.set(zmq::sockopt::sndhwm, 4096);  // per receiver, as usolver-live's own publisher
  s.set(zmq::sockopt::xpub_verbose, 1);  // every joiner reaches the workers, which greet it with skeletons
  s.set(zmq::sockopt::maxmsgsize, max_subscription_bytes);
  s.set(zmq::sockopt::handshake_ivl, handshake_timeout_ms);
  apply_security(s, security);
  auto guard = guard_for(context, s, endpoint);
  bind_endpoint(s, endpoint, std::chrono::seconds(2));  // remade after a revocation: the old listener goes a moment later
  return {std::move(s), std::move(guard)};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One endpoint for receivers in front of sharded usolver-live workers (ZeroMQ's XSUB/XPUB proxy).",
               "usolver-proxy"};
  std::string workers = "tcp://127.0.0.1:5552", out = "tcp://127.0.0.1:5551";
  double duration_s = 0;
  bool json = false;
  app.add_option("--workers", workers, "endpoint to bind for the workers (usolver-live --out-connect --out ENDPOINT)")
      ->capture_default_str();
  app.add_option("--out", out, "endpoint to bind for receivers (usolver-listen --from, the receiver library)")->capture_default_str();
  CurveFlags curve;
  curve.add_server_flags(app);
  app.footer("With --curve-key, CURVE guards the receivers' side; keep the workers' side on this host (ipc:// or loopback) "
               "or a private network.");
  add_duration_flag(app, duration_s);
  app.add_flag("--json", json, "at the end, print the messages forwarded as one JSON object on stdout");
  return tool_main(app, argc, argv, [&] {
    const auto security = curve.security();
    // Signals go to the steering thread alone, so the proxy is ended by its control socket, with
    // its statistics, and never interrupted mid-message. Blocked before ZeroMQ starts its threads.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    zmq::context_t context(1);
    std::unique_ptr<ZapAuthenticator> authenticator;
    if (security.role == SocketSecurity::Role::curve_server)
      authenticator = std::make_unique<ZapAuthenticator>(context, curve.clients_dir);
    Listening from_workers;  // its guard goes before its socket
    from_workers.socket = bound(context, zmq::socket_type::xsub, workers, 100000, &from_workers.guard);
    auto to_receivers = receivers_socket(context, out, security);
    const std::string bound_out = to_receivers.socket.get(zmq::sockopt::last_endpoint);  // a "*" port stays the same when remade
    auto control = bound(context, zmq::socket_type::pair, control_endpoint);
    spdlog::info("workers -> {} -> receivers on {}{}", workers, out, curve.key_file.empty() ? "" : " (CURVE)");
    std::vector<std::uint64_t> statistics;
    const auto start_ns = monotonic_ns();
    for (;;) {
      bool revoked = false;
      std::thread steering([&] {
        pthread_sigmask(SIG_UNBLOCK, &signals, nullptr);  // the one thread that takes SIGINT / SIGTERM
        revoked = steer(context, start_ns, duration_s, authenticator.get(), {from_workers.guard.get(), to_receivers.guard.get()}, statistics);
      });
      const int rc = zmq_proxy_steerable(from_workers.socket.handle(), to_receivers.socket.handle(), nullptr, control.handle());
      const int error = rc != 0 ? zmq_errno() : 0;
      if (rc != 0) request_stop();  // the proxy failed: so does the steering
      steering.join();
      if (rc != 0) throw std::runtime_error(std::string("the proxy stopped: ") + zmq_strerror(error));
      if (!revoked) break;
      // A receiver's key was revoked: every receiver's session ends, the admitted ones reconnect.
      to_receivers.guard.reset();
      to_receivers.socket.close();
      to_receivers = receivers_socket(context, bound_out, security);
    }
    if (statistics.size() == 8)
      spdlog::info("forwarded {} messages ({} bytes) from the workers, {} subscriptions from receivers", statistics[0],
                   statistics[1], statistics[4]);
    if (json) {
      nlohmann::json summary = {{"workers", workers}, {"out", out}};
      if (statistics.size() == 8)
        summary.update({{"messages_from_workers", statistics[0]}, {"bytes_from_workers", statistics[1]},
                        {"subscriptions_from_receivers", statistics[4]}});
      std::printf("%s\n", summary.dump().c_str());
      std::fflush(stdout);
    }
    return exit_ok;
  });
}
