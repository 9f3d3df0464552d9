#include "usolver/capture/qtm_client.hpp"

#include <arpa/inet.h>
#include <netinet/tcp.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <thread>

#include "socket_fd.hpp"
#include "usolver/capture/capture_url.hpp"
#include "usolver/capture/qtm_packet.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/core/rate_limited_log.hpp"

namespace usolver {

using namespace capture_detail;

namespace {
constexpr std::uint64_t retry_ns = 1'000'000'000;
constexpr const char* protocol_version = "1.24";
}  // namespace

QtmClientOptions parse_qtm_url(const std::string& url, const CaptureOptions& options) {
  const auto u = parse_capture_url(url);
  if (!u.query.empty()) throw BadInputError("'" + url + "': qtm:// takes no query (the subject comes from the labels or --subject)");
  QtmClientOptions o;
  o.host = u.host;
  if (u.port) o.port = u.port;
  if (!options.subject.empty()) o.subject = options.subject;
  return o;
}

struct QtmClient::Impl {
  QtmClient& self;
  QtmClientOptions options;
  sockaddr_in server{};
  SocketFd socket;
  bool connecting = false, greeted = false, had_session = false;
  std::deque<std::string> pending;  // commands sent whose response has not come
  QtmStream stream;
  std::uint64_t last_attempt_ns = 0, last_parameters_ns = 0;
  double rate_hz = 0;
  struct Group {
    std::string subject;
    std::vector<std::size_t> index;  // into the label list
    std::vector<std::string> names;
  };
  std::vector<std::string> labels;
  std::vector<Group> groups;
  bool have_labels = false;
  QtmFrame frame;
  RateLimitedLog bad_log;

  Impl(QtmClient& s, QtmClientOptions o) : self(s), options(std::move(o)) {
    server = ipv4_address(options.host, options.port, "qtm:// host");
  }

  void close(const std::string& why) {
    if (socket && greeted) spdlog::warn("qtm: lost {}: {}; reconnecting every second", self.url(), why);
    socket.reset();
    connecting = greeted = false;
    pending.clear();
    stream = QtmStream{};
  }

  void send(const std::string& command) {
    const auto p = encode_qtm(QtmType::command, command);
    if (::send(socket.get(), p.data(), p.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(p.size())) return close("a command could not be sent");
    pending.push_back(command);
  }

  void start_connect(std::uint64_t now) {
    last_attempt_ns = now;
    socket = SocketFd(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
    const int one = 1;
    ::setsockopt(socket.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (::connect(socket.get(), reinterpret_cast<const sockaddr*>(&server), sizeof server) != 0 && errno != EINPROGRESS)
      return socket.reset();
    connecting = true;
  }

  void take_labels(const std::string& xml) {
    std::string error;
    auto l = qtm_labels(xml, error);
    if (!error.empty()) {
      ++self.totals_.malformed;
      bad_log.warn("qtm: the 3D parameters from " + self.url() + " are unusable: " + error);
      return;
    }
    if (const auto f = xml.find("<Frequency>"); f != std::string::npos) rate_hz = std::atof(xml.c_str() + f + 11);
    if (l == labels && have_labels) return;
    labels = std::move(l);
    have_labels = true;
    ++self.totals_.model_changes;
    groups.clear();
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const auto colon = labels[i].rfind(':');
      const std::string subject = colon == std::string::npos || colon == 0 ? options.subject : labels[i].substr(0, colon);
      auto g = std::find_if(groups.begin(), groups.end(), [&](const Group& x) { return x.subject == subject; });
      if (g == groups.end()) g = groups.insert(groups.end(), Group{subject, {}, {}});
      g->index.push_back(i);
      g->names.push_back(labels[i]);
    }
    std::string names;
    for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.subject + " (" + std::to_string(g.names.size()) + " markers)";
    spdlog::info("qtm: {} labels at {:g} Hz: {}", labels.size(), rate_hz, names.empty() ? "none" : names);
  }

  void take_frame(const QtmPacket& p, std::uint64_t now, std::vector<MarkerFrame>& out) {
    if (const auto error = decode_qtm_frame(p.body.data(), p.body.size(), frame); !error.empty()) {
      ++self.totals_.malformed;
      return bad_log.warn("qtm: skipped a data packet from " + self.url() + ": " + error);
    }
    if (!pending.empty() && pending.front().rfind("StreamFrames", 0) == 0) pending.pop_front();
    if (!frame.has_3d) return;
    ++self.totals_.frames;
    if (!have_labels || frame.markers.size() != labels.size()) {
      ++self.totals_.without_names;
      if (now - last_parameters_ns >= retry_ns) {  // the labels changed under us: ask again
        send("GetParameters General 3D");
        last_parameters_ns = now;
      }
      return;
    }
    if (!self.admit_frame_number(frame.frame)) return;
    const auto received = wall_clock_ns();
    for (const auto& g : groups) {
      MarkerFrame& f = out.emplace_back();
      f.subject = g.subject;
      f.frame_number = frame.frame;
      f.capture_time_ns = received;
      f.frame_rate_hz = static_cast<float>(rate_hz);
      f.names = g.names;
      f.positions_mm.resize(g.index.size());
      f.validity.resize(g.index.size());
      for (std::size_t k = 0; k < g.index.size(); ++k) {
        const auto& m = frame.markers[g.index[k]];
        const bool seen = std::isfinite(m[0]) && std::isfinite(m[1]) && std::isfinite(m[2]);
        f.positions_mm[k] = seen ? Vec3f{m[0], m[1], m[2]} : Vec3f{};
        f.validity[k] = seen ? MarkerValidity::valid : MarkerValidity::missing;
      }
    }
  }

  void take_response(const QtmPacket& p, std::uint64_t now) {
    const std::string command = pending.empty() ? "" : pending.front();
    if (!pending.empty()) pending.pop_front();
    if (p.type == QtmType::error) {
      if (command == "StreamFrames AllFrames 3DRes") {  // no residuals on offer: plain 3D
        send("StreamFrames AllFrames 3D");
        return;
      }
      bad_log.warn("qtm: " + self.url() + " answered '" + command + "' with an error: " + p.text());
      return;
    }
    if (p.type == QtmType::xml) {
      take_labels(p.text());
      if (command == "GetParameters General 3D" && last_parameters_ns == 0) {
        last_parameters_ns = now;
        send("StreamFrames AllFrames 3DRes");  // pending until its first frame: it has no reply when it works
      }
    }
  }

  void handle(const QtmPacket& p, std::uint64_t now, std::vector<MarkerFrame>& out) {
    ++self.totals_.packets;
    self.heard_from_server();
    if (!greeted) {
      if (p.type != QtmType::command || p.text().rfind("QTM RT Interface connected", 0) != 0) {
        ++self.totals_.malformed;
        return close("expected the greeting 'QTM RT Interface connected', got '" + p.text().substr(0, 60) + "'");
      }
      greeted = true;
      if (had_session) {
        ++self.totals_.reconnects;
        self.forget_frame_numbers();
      }
      had_session = true;
      have_labels = false;
      last_parameters_ns = 0;
      spdlog::info("qtm: connected to {}", self.url());
      send(std::string("Version ") + protocol_version);
      send("GetParameters General 3D");
      return;
    }
    switch (p.type) {
      case QtmType::data: return take_frame(p, now, out);
      case QtmType::command: case QtmType::xml: case QtmType::error: return take_response(p, now);
      case QtmType::event: case QtmType::no_more_data: return;  // capture started or stopped, the file ended
      default: ++self.totals_.malformed; bad_log.warn("qtm: skipped a packet of unknown type " + std::to_string(static_cast<std::uint32_t>(p.type)));
    }
  }

  void read(std::vector<MarkerFrame>& out) {
    std::uint8_t buffer[65536];
    for (int i = 0; i < 64 && socket; ++i) {
      const auto n = ::recv(socket.get(), buffer, sizeof buffer, MSG_DONTWAIT);
      if (n == 0) return close("the server closed the connection");
      if (n < 0) {
        if (errno != EAGAIN && errno != EWOULDBLOCK) close(std::strerror(errno));
        return;
      }
      stream.feed(buffer, static_cast<std::size_t>(n));
      QtmPacket p;
      const auto now = monotonic_ns();
      while (socket && stream.next(p)) handle(p, now, out);
      if (!stream.error().empty()) {
        ++self.totals_.malformed;
        return close(stream.error());
      }
    }
  }
};

QtmClient::QtmClient(const std::string& url, QtmClientOptions options)
    : CaptureSource(url), impl_(std::make_unique<Impl>(*this, std::move(options))) {}
QtmClient::~QtmClient() = default;

void QtmClient::poll(std::vector<MarkerFrame>& out, std::chrono::milliseconds timeout) {
  auto& i = *impl_;
  const auto now = monotonic_ns();
  if (!i.socket) {
    if (now - i.last_attempt_ns < retry_ns) {
      const auto wait = std::min<std::uint64_t>(timeout.count(), (retry_ns - (now - i.last_attempt_ns)) / 1'000'000);
      std::this_thread::sleep_for(std::chrono::milliseconds(wait));
      return;
    }
    i.start_connect(now);
    if (!i.socket) return;
  }
  if (i.connecting) {
    pollfd p{i.socket.get(), POLLOUT, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) {
      if (monotonic_ns() - i.last_attempt_ns > 2 * retry_ns) i.close("connecting timed out");
      return;
    }
    int error = 0;
    socklen_t len = sizeof error;
    ::getsockopt(i.socket.get(), SOL_SOCKET, SO_ERROR, &error, &len);
    if (error != 0) return i.close(std::strerror(error));
    i.connecting = false;
  }
  if (wait_readable({i.socket.get()}, timeout)[0]) i.read(out);
}

}  // namespace usolver
