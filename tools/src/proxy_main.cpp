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
#include "usolver/tools/tool_main.hpp"
#include "usolver/transport/zap_authenticator.hpp"

namespace {

using namespace usolver;

constexpr const char* control_endpoint = "inproc://usolver-proxy-control";

zmq::socket_t bound(zmq::context_t& context, zmq::socket_type type, const std::string& endpoint) {
  zmq::socket_t s(context, type);
  s.set(zmq::sockopt::linger, 0);
  try {
    s.bind(endpoint);
  } catch (const zmq::error_t& e) {
    throw BindError("cannot bind " + endpoint + ": " + e.what());
  }
  return s;
}

// Until a signal or the duration, then asks the proxy for its statistics and ends it. Owns its
// end of the control pair. The 8 statistics are ZeroMQ's: messages and bytes in and out of the
// workers' side, then of the receivers' side.
void steer(zmq::context_t& context, double duration_s, std::vector<std::uint64_t>& statistics, const sigset_t& signals) {
  pthread_sigmask(SIG_UNBLOCK, &signals, nullptr);  // the one thread that takes SIGINT / SIGTERM
  zmq::socket_t control(context, zmq::socket_type::pair);
  control.set(zmq::sockopt::linger, 0);
  control.set(zmq::sockopt::rcvtimeo, 1000);
  control.connect(control_endpoint);
  const auto start = monotonic_ns();
  while (!stop_requested() && (duration_s <= 0 || static_cast<double>(monotonic_ns() - start) / 1e9 < duration_s))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  control.send(zmq::str_buffer("STATISTICS"), zmq::send_flags::dontwait);
  zmq::message_t part;
  do {
    if (!control.recv(part)) break;  // the proxy already ended (a signal interrupted it)
    if (part.size() == sizeof(std::uint64_t)) statistics.push_back(*part.data<std::uint64_t>());
  } while (part.more());
  control.send(zmq::str_buffer("TERMINATE"), zmq::send_flags::dontwait);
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
  app.add_option("--duration", duration_s, "stop after this many seconds (0 = until Ctrl-C)");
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
    auto from_workers = bound(context, zmq::socket_type::xsub, workers);
    from_workers.set(zmq::sockopt::rcvhwm, 100000);
    zmq::socket_t to_receivers(context, zmq::socket_type::xpub);
    to_receivers.set(zmq::sockopt::linger, 0);
    to_receivers.set(zmq::sockopt::sndhwm, 4096);  // per receiver, as usolver-live's own publisher
    to_receivers.set(zmq::sockopt::xpub_verbose, 1);  // every joiner reaches the workers, which greet it with skeletons
    apply_security(to_receivers, security);
    try {
      to_receivers.bind(out);
    } catch (const zmq::error_t& e) {
      throw BindError("cannot bind " + out + ": " + e.what());
    }
    auto control = bound(context, zmq::socket_type::pair, control_endpoint);
    spdlog::info("workers -> {} -> receivers on {}{}", workers, out, curve.key_file.empty() ? "" : " (CURVE)");
    std::vector<std::uint64_t> statistics;
    std::thread steering([&] { steer(context, duration_s, statistics, signals); });
    const int rc = zmq_proxy_steerable(from_workers.handle(), to_receivers.handle(), nullptr, control.handle());
    const int error = rc != 0 ? zmq_errno() : 0;
    request_stop();  // the proxy ended (terminated, or failed): so does the steering
    steering.join();
    if (rc != 0) throw std::runtime_error(std::string("the proxy stopped: ") + zmq_strerror(error));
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
