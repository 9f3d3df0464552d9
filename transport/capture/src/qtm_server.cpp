#include "usolver/capture/qtm_server.hpp"

#include <arpa/inet.h>
#include <netinet/tcp.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "socket_fd.hpp"
#include "usolver/capture/qtm_packet.hpp"
#include "usolver/core/errors.hpp"

namespace usolver {

using namespace capture_detail;

namespace {
constexpr std::size_t max_clients = 16;
constexpr std::uint8_t event_rt_from_file_started = 8;
}  // namespace

struct QtmServer::Impl {
  QtmServerOptions options;
  SocketFd listener;
  std::vector<std::string> labels;
  double frequency_hz = 0;
  struct Client {
    SocketFd socket;
    std::string peer;
    QtmStream stream;
    bool streaming = false, residuals = false;
    std::uint32_t divisor = 1, sent = 0;
  };
  std::vector<Client> clients;
  QtmFrame last;  // for GetCurrentFrame
  std::vector<std::array<float, 3>> markers;  // a MarkerFrame's, as QTM sends them

  bool send(Client& c, const std::vector<std::uint8_t>& p) {
    // Loopback and small packets: a full socket buffer means the client stopped reading.
    return ::send(c.socket.get(), p.data(), p.size(), MSG_NOSIGNAL | MSG_DONTWAIT) == static_cast<ssize_t>(p.size());
  }
  void reply(Client& c, const std::string& text) { send(c, encode_qtm(QtmType::command, text)); }
  void error(Client& c, const std::string& text) { send(c, encode_qtm(QtmType::error, text)); }

  std::vector<std::uint8_t> frame_packet(const QtmFrame& f, bool residuals) {
    QtmFrame copy = f;
    copy.residuals = residuals;
    copy.residual.assign(residuals ? f.markers.size() : 0, 0.f);
    for (std::size_t k = 0; k < copy.residual.size(); ++k)
      if (!std::isfinite(f.markers[k][0])) copy.residual[k] = -1.f;  // QTM's residual of a missing marker
    return encode_qtm_frame(copy);
  }

  // "3D", "3DRes" or both; anything else is refused with the reason.
  bool parse_components(std::istringstream& words, bool& residuals, std::string& problem) {
    bool any = false;
    for (std::string w; words >> w;) {
      if (w == "3D") any = true, residuals = false;
      else if (w == "3DRes") any = true, residuals = true;
      else if (w.rfind("UDP", 0) == 0) return problem = "usolver-replay streams over TCP only", false;
      else return problem = "usolver-replay serves the components 3D and 3DRes, not '" + w + "'", false;
    }
    if (!any) problem = "no component asked for (3D or 3DRes)";
    return any;
  }

  void command(Client& c, const std::string& text) {
    std::istringstream words(text);
    std::string verb;
    words >> verb;
    if (verb == "Version") {
      std::string v;
      words >> v;
      int major = 0, minor = 0;
      if (std::sscanf(v.c_str(), "%d.%d", &major, &minor) == 2 && major == 1 && minor >= 0 && minor <= 26)
        return reply(c, "Version set to " + v);
      return error(c, "Version NOT supported");
    }
    if (verb == "QTMVersion") return reply(c, "QTM Version is usolver-replay, RT protocol 1.26");
    if (verb == "ByteOrder") return reply(c, "Byte order is little endian");
    if (verb == "GetState") return void(send(c, encode_qtm(QtmType::event, std::vector<std::uint8_t>{event_rt_from_file_started})));
    if (verb == "GetParameters") {
      bool general = false, three_d = false;
      for (std::string w; words >> w;) {
        if (w == "All") general = three_d = true;
        else if (w == "General") general = true;
        else if (w == "3D") three_d = true;
      }
      if (!general && !three_d) return error(c, "usolver-replay has the parameters General and 3D only");
      return void(send(c, encode_qtm(QtmType::xml, qtm_parameters_xml(labels, frequency_hz, general, three_d))));
    }
    if (verb == "GetCurrentFrame") {
      bool residuals = false;
      std::string problem;
      if (!parse_components(words, residuals, problem)) return error(c, problem);
      if (last.markers.empty()) return void(send(c, encode_qtm(QtmType::no_more_data, std::vector<std::uint8_t>{})));
      return void(send(c, frame_packet(last, residuals)));
    }
    if (verb == "StreamFrames") {
      std::string rate;
      words >> rate;
      if (rate == "Stop") {
        c.streaming = false;
        return;
      }
      std::uint32_t divisor = 1;
      double hz = 0;
      if (rate == "AllFrames") divisor = 1;
      else if (std::sscanf(rate.c_str(), "FrequencyDivisor:%u", &divisor) == 1 && divisor >= 1) {
      } else if (std::sscanf(rate.c_str(), "Frequency:%lf", &hz) == 1 && hz > 0) {
        divisor = frequency_hz > 0 ? std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(frequency_hz / hz))) : 1;
      } else {
        return error(c, "expected AllFrames, Frequency:N or FrequencyDivisor:N, got '" + rate + "'");
      }
      bool residuals = false;
      std::string problem;
      if (!parse_components(words, residuals, problem)) return error(c, problem);
      c.streaming = true;
      c.residuals = residuals;
      c.divisor = divisor;
      c.sent = 0;
      spdlog::info("qtm server: {} streams {} every {} frame(s)", c.peer, residuals ? "3DRes" : "3D", divisor);
      return;  // StreamFrames has no reply
    }
    if (verb == "TakeControl" || verb == "ReleaseControl" || verb == "New" || verb == "Close" || verb == "Start" || verb == "Stop" ||
        verb == "Load" || verb == "Save" || verb == "LoadProject" || verb == "Trig" || verb == "SetQTMEvent")
      return error(c, "usolver-replay replays a file; it cannot " + verb);
    return error(c, "Parse error");
  }

  void read(Client& c) {
    std::uint8_t buffer[16384];
    for (int k = 0; k < 16; ++k) {
      const auto n = ::recv(c.socket.get(), buffer, sizeof buffer, MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK)) return c.socket.reset();
      if (n < 0) return;
      c.stream.feed(buffer, static_cast<std::size_t>(n));
      QtmPacket p;
      while (c.stream.next(p)) {
        if (p.type == QtmType::command) command(c, p.text());
        else error(c, "expected a command packet");
      }
      if (!c.stream.error().empty()) {
        spdlog::warn("qtm server: dropped {}: {}", c.peer, c.stream.error());
        return c.socket.reset();
      }
    }
  }
};

QtmServer::QtmServer(QtmServerOptions options) : impl_(std::make_unique<Impl>()) {
  auto& i = *impl_;
  i.options = std::move(options);
  const auto address = ipv4_address(i.options.bind, i.options.port, "the QTM server's address");
  i.listener = SocketFd(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  const int one = 1;
  ::setsockopt(i.listener.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(i.listener.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 || ::listen(i.listener.get(), 16) != 0)
    throw BindError("cannot listen on TCP " + to_string(address) + ": " + std::strerror(errno));
}

QtmServer::~QtmServer() = default;

void QtmServer::set_labels(std::vector<std::string> labels, double frequency_hz) {
  impl_->labels = std::move(labels);
  impl_->frequency_hz = frequency_hz;
}

void QtmServer::serve(std::chrono::milliseconds wait) {
  auto& i = *impl_;
  std::vector<int> fds{i.listener.get()};
  for (const auto& c : i.clients) fds.push_back(c.socket.get());
  const auto ready = wait_readable(fds, wait);
  if (ready[0]) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    SocketFd s(::accept4(i.listener.get(), reinterpret_cast<sockaddr*>(&from), &len, SOCK_NONBLOCK | SOCK_CLOEXEC));
    if (s && i.clients.size() < max_clients) {
      const int one = 1;
      ::setsockopt(s.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      i.clients.push_back({std::move(s), to_string(from), {}, false, false, 1, 0});
      spdlog::info("qtm server: client {} connected", i.clients.back().peer);
      i.reply(i.clients.back(), "QTM RT Interface connected");
    }
  }
  for (std::size_t k = 0; k + 1 < ready.size() && k < i.clients.size(); ++k)
    if (ready[k + 1]) i.read(i.clients[k]);
  for (auto it = i.clients.begin(); it != i.clients.end();) {
    if (!it->socket) {
      spdlog::info("qtm server: client {} left", it->peer);
      it = i.clients.erase(it);
    } else {
      ++it;
    }
  }
}

void QtmServer::send_frame(std::uint32_t frame, std::uint64_t timestamp_us, const std::vector<std::array<float, 3>>& markers_mm) {
  auto& i = *impl_;
  i.last.frame = frame;
  i.last.timestamp_us = timestamp_us;
  i.last.markers = markers_mm;
  std::vector<std::uint8_t> packets[2];
  for (auto& c : i.clients) {
    if (!c.streaming || c.sent++ % c.divisor != 0) continue;
    auto& p = packets[c.residuals];
    if (p.empty()) p = i.frame_packet(i.last, c.residuals);
    if (!i.send(c, p)) spdlog::debug("qtm server: {} is not reading; a frame was not sent", c.peer);
  }
}

void QtmServer::send_frame(const std::vector<MarkerFrame>& subjects, std::uint64_t timestamp_us) {
  if (subjects.empty()) return;
  auto& m = impl_->markers;
  m.clear();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const auto& f : subjects)
    for (std::size_t k = 0; k < f.positions_mm.size(); ++k) {
      const bool seen = k < f.validity.size() && f.validity[k] == MarkerValidity::valid;
      const auto& p = f.positions_mm[k];
      m.push_back(seen ? std::array<float, 3>{p.x, p.y, p.z} : std::array<float, 3>{nan, nan, nan});
    }
  send_frame(static_cast<std::uint32_t>(subjects.front().frame_number), timestamp_us, m);
}

void QtmServer::end_of_data() {
  for (auto& c : impl_->clients)
    if (c.streaming) {
      impl_->send(c, encode_qtm(QtmType::no_more_data, std::vector<std::uint8_t>{}));
      c.streaming = false;
    }
}

std::size_t QtmServer::clients() const noexcept { return impl_->clients.size(); }
std::size_t QtmServer::streaming_clients() const noexcept {
  std::size_t n = 0;
  for (const auto& c : impl_->clients) n += c.streaming;
  return n;
}
std::uint16_t QtmServer::port() const noexcept { return local_port(impl_->listener); }

}  // namespace usolver
