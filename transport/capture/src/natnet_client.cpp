#include "usolver/capture/natnet_client.hpp"

#include <arpa/inet.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "socket_fd.hpp"
#include "usolver/capture/capture_url.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/core/rate_limited_log.hpp"

namespace usolver {

using namespace capture_detail;

namespace {

constexpr std::uint64_t retry_ns = 1'000'000'000;  // CONNECT, REQUEST_MODELDEF and KEEPALIVE: once a second
constexpr std::uint64_t model_retry_ns = 250'000'000;  // REQUEST_MODELDEF after "models changed": soon, not on every frame
constexpr int max_datagrams_per_poll = 512;

NatNetVersion parse_version(const std::string& text, const std::string& url) {
  NatNetVersion v;
  char dot = 0;
  if (std::sscanf(text.c_str(), "%d%c%d", &v.major, &dot, &v.minor) != 3 || dot != '.' || v.major < 3 || v.major > 4 || v.minor < 0 ||
      v.minor > 9)
    throw BadInputError("'" + url + "': version= takes a NatNet version from 3.0 to 4.9, got '" + text + "'");
  return v;
}

}  // namespace

NatNetClientOptions parse_natnet_url(const std::string& url) {
  const auto u = parse_capture_url(url);
  NatNetClientOptions o;
  o.host = u.host;
  if (u.port) o.command_port = u.port;
  for (const auto& [key, value] : u.query) {
    if (key == "local") o.local = value;
    else if (key == "multicast") o.multicast = value;
    else if (key == "data_port") {
      try {
        const int p = std::stoi(value);
        if (p < 0 || p > 65535) throw std::out_of_range(value);
        o.data_port = static_cast<std::uint16_t>(p);
      } catch (const std::exception&) {
        throw BadInputError("'" + url + "': data_port= takes 0 to 65535, got '" + value + "'");
      }
    } else if (key == "up") {
      if (value != "y" && value != "z") throw BadInputError("'" + url + "': up= takes y or z, got '" + value + "'");
      o.up = value == "y" ? NatNetUp::y : NatNetUp::z;
    } else if (key == "version") o.version = parse_version(value, url);
    else throw BadInputError("'" + url + "': unknown query key '" + key + "' (known: local, multicast, data_port, up, version)");
  }
  return o;
}

struct NatNetClient::Impl {
  NatNetClient& self;
  NatNetClientOptions options;
  sockaddr_in server{};
  SocketFd command, data;
  NatNetVersion version;
  std::optional<NatNetSubjects> subjects;
  std::vector<std::uint8_t> model_bytes;  // the MODELDEF message in use, as received: a changed one differs
  bool have_server_info = false, session_lost = false, bitstream_pending = false;
  bool model_wanted = false;  // a frame said the models changed (Motive may say it on one frame only)
  std::uint64_t last_connect_ns = 0, last_keep_alive_ns = 0, last_modeldef_request_ns = 0;
  std::int32_t last_frame = 0;
  std::uint64_t clock_hz = 0;  // of the frames' tick timestamps (SERVERINFO)
  double last_timestamp_s = 0, rate_hz = 0;
  RateLimitedLog bad_log;
  std::vector<std::uint8_t> buffer = std::vector<std::uint8_t>(65536);

  Impl(NatNetClient& s, NatNetClientOptions o) : self(s), options(std::move(o)), version(options.version.value_or(NatNetVersion{})) {
    server = ipv4_address(options.host, options.command_port, "natnet:// host");
    const bool loopback = (ntohl(server.sin_addr.s_addr) >> 24) == 127;
    const std::string local = options.local.empty() ? (loopback ? "127.0.0.1" : "0.0.0.0") : options.local;
    command = udp_socket(ipv4_address(local, 0, "natnet:// local="), false);
    if (!options.multicast.empty()) {
      const auto group = ipv4_address(options.multicast, options.data_port, "natnet:// multicast=");
      data = udp_socket(group, true);
      join_multicast(data, group, ipv4_address(local, 0, "natnet:// local="));
    } else if (options.data_port != 0) {
      try {
        data = udp_socket(ipv4_address(local, options.data_port, "natnet:// local="), true);
      } catch (const BindError& e) {  // frames still come to the command socket from servers that answer there
        spdlog::warn("natnet: {}; taking frames on the command socket only", e.what());
      }
    }
  }

  void send(const std::vector<std::uint8_t>& message) {
    ::sendto(command.get(), message.data(), message.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&server), sizeof server);
  }

  void request_modeldef(std::uint64_t now, bool force = false) {
    model_wanted = true;
    if (!force && now - last_modeldef_request_ns < model_retry_ns) return;
    send(encode_natnet(NatNetId::request_modeldef));
    last_modeldef_request_ns = now;
    model_wanted = false;
  }

  void tick(std::uint64_t now) {
    if (self.state() == CaptureState::silent && have_server_info) {
      have_server_info = false;  // the server went away: connect again until it answers
      session_lost = true;
      spdlog::warn("natnet: {} is silent; reconnecting every second", self.url());
    }
    if (!have_server_info && now - last_connect_ns >= retry_ns) {
      NatNetConnect c{"usolver", {}};
      if (options.version) c.version = {static_cast<std::uint8_t>(options.version->major), static_cast<std::uint8_t>(options.version->minor), 0, 0};
      send(encode_natnet(NatNetId::connect, c));
      last_connect_ns = now;
    }
    if ((have_server_info && !subjects && now - last_modeldef_request_ns >= retry_ns) || model_wanted) request_modeldef(now);
    if (options.multicast.empty() && have_server_info && now - last_keep_alive_ns >= retry_ns) {
      send(encode_natnet(NatNetId::keep_alive));
      last_keep_alive_ns = now;
    }
  }

  void take_server_info(const NatNetServerInfo& info, std::uint64_t now) {
    if (session_lost) {
      ++self.totals_.reconnects;
      self.forget_frame_numbers();
      session_lost = false;
    }
    have_server_info = true;
    clock_hz = info.clock_hz;
    const NatNetVersion server_version{info.natnet_version[0], info.natnet_version[1]};
    spdlog::info("natnet: {} {}.{}.{}.{} at {}, NatNet {}.{}", info.application, info.app_version[0], info.app_version[1],
                 info.app_version[2], info.app_version[3], self.url(), server_version.major, server_version.minor);
    version = server_version;
    if (options.version && !(*options.version == server_version) && options.multicast.empty() && server_version.major >= 4) {
      send(encode_natnet(NatNetId::request, "Bitstream," + std::to_string(options.version->major) + "." +
                                                std::to_string(options.version->minor)));
      bitstream_pending = true;
    }
    subjects.reset();  // a new session's names may differ
    model_bytes.clear();
    request_modeldef(now, true);
  }

  void take_modeldef(const NatNetModelDef& m, const std::uint8_t* bytes, std::size_t n) {
    if (subjects && model_bytes.size() == n && std::equal(bytes, bytes + n, model_bytes.begin())) return;
    model_bytes.assign(bytes, bytes + n);
    subjects.emplace(m);
    ++self.totals_.model_changes;
    std::string names;
    for (const auto& s : m.marker_sets)
      if (s.name != "all") names += (names.empty() ? "" : ", ") + s.name + " (" + std::to_string(s.markers.size()) + " markers)";
    spdlog::info("natnet: model definition: {}", names.empty() ? "no marker sets" : names);
  }

  void take_frame(const NatNetFrame& f, std::uint64_t now, std::vector<MarkerFrame>& out) {
    ++self.totals_.frames;
    if (f.models_changed()) request_modeldef(now);
    if (!subjects) {
      ++self.totals_.without_names;
      request_modeldef(now);
      return;
    }
    if (!self.admit_frame_number(f.frame)) return;
    const auto frames = static_cast<double>(f.frame) - last_frame;
    const double dt = f.timestamp_s - last_timestamp_s;
    if (frames >= 1 && frames <= 16 && dt > 0) {  // the rate from Motive's own clock, smoothed
      const double r = frames / dt;
      rate_hz = rate_hz == 0 ? r : 0.9 * rate_hz + 0.1 * r;
    }
    last_frame = f.frame;
    last_timestamp_s = f.timestamp_s;
    subjects->to_marker_frames(f, options.up, capture_time_ns(f), static_cast<float>(std::round(rate_hz * 100) / 100), out);
  }

  // When the cameras saw the frame, on the host's clock: the receive time less what Motive's own
  // clock says passed from mid-exposure to transmit (a plausible interval only; else the receive time).
  std::uint64_t capture_time_ns(const NatNetFrame& f) const {
    const auto received = wall_clock_ns();
    if (clock_hz == 0 || f.mid_exposure_ticks == 0 || f.transmit_ticks < f.mid_exposure_ticks) return received;
    const double behind_s = static_cast<double>(f.transmit_ticks - f.mid_exposure_ticks) / static_cast<double>(clock_hz);
    return behind_s < 1.0 ? received - static_cast<std::uint64_t>(behind_s * 1e9) : received;
  }

  void take_other(const NatNetOther& m) {
    if (m.id == NatNetId::response && bitstream_pending) {
      bitstream_pending = false;
      version = *options.version;
      spdlog::info("natnet: the server streams NatNet {}.{} now", version.major, version.minor);
    }
  }

  void handle(const std::uint8_t* bytes, std::size_t n, std::vector<MarkerFrame>& out) {
    ++self.totals_.packets;
    self.heard_from_server();
    const auto now = monotonic_ns();
    NatNetMessage message;
    const auto r = decode_natnet(bytes, n, version, message);
    if (!r.ok()) {
      ++self.totals_.malformed;
      bad_log.warn(fmt::format("natnet: skipped a {}-byte packet from {}: {}", n, self.url(), r.error));
      return;
    }
    if (const auto* f = std::get_if<NatNetFrame>(&message)) take_frame(*f, now, out);
    else if (const auto* m = std::get_if<NatNetModelDef>(&message)) take_modeldef(*m, bytes, n);
    else if (const auto* s = std::get_if<NatNetServerInfo>(&message)) take_server_info(*s, now);
    else if (const auto* o = std::get_if<NatNetOther>(&message)) take_other(*o);
  }

  void drain(const SocketFd& s, std::vector<MarkerFrame>& out) {
    for (int i = 0; i < max_datagrams_per_poll; ++i) {
      const auto n = ::recv(s.get(), buffer.data(), buffer.size(), MSG_DONTWAIT);
      if (n < 0) return;
      handle(buffer.data(), static_cast<std::size_t>(n), out);
    }
  }
};

NatNetClient::NatNetClient(const std::string& url, NatNetClientOptions options)
    : CaptureSource(url), impl_(std::make_unique<Impl>(*this, std::move(options))) {}

NatNetClient::~NatNetClient() {
  if (impl_->have_server_info) impl_->send(encode_natnet(NatNetId::disconnect));
}

void NatNetClient::poll(std::vector<MarkerFrame>& out, std::chrono::milliseconds timeout) {
  auto& i = *impl_;
  i.tick(monotonic_ns());
  std::vector<int> fds{i.command.get()};
  if (i.data) fds.push_back(i.data.get());
  const auto ready = wait_readable(fds, timeout);
  if (ready[0]) i.drain(i.command, out);
  if (ready.size() > 1 && ready[1]) i.drain(i.data, out);
}

}  // namespace usolver
