#include "usolver/capture/natnet_server.hpp"

#include <arpa/inet.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include "socket_fd.hpp"
#include "usolver/core/clock.hpp"
#include <algorithm>
#include <cstdio>

namespace usolver {

using namespace capture_detail;

namespace {
constexpr std::uint64_t client_timeout_ns = 10'000'000'000;
constexpr std::size_t max_clients = 16;
constexpr std::int32_t first_asset_id = 1;
}  // namespace

struct NatNetServer::Impl {
  NatNetServerOptions options;
  SocketFd socket;
  struct Client {
    sockaddr_in address{};
    NatNetVersion version;
    std::uint64_t last_heard_ns = 0;
    bool stale_model = false;  // the subjects changed since it last asked for the model definition
    bool has_model = false;    // it asked for the model definition: it can name what frames carry
  };
  std::vector<Client> clients;
  NatNetModelDef model;
  std::uint64_t started_ns = monotonic_ns();
  std::vector<std::uint8_t> buffer = std::vector<std::uint8_t>(65536);

  void send_to(const sockaddr_in& to, const std::vector<std::uint8_t>& m) {
    ::sendto(socket.get(), m.data(), m.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }

  Client* find(const sockaddr_in& from) {
    for (auto& c : clients)
      if (same_peer(c.address, from)) return &c;
    return nullptr;
  }

  NatNetServerInfo server_info() const {
    NatNetServerInfo s;
    s.application = "usolver-replay";
    s.app_version = {0, 0, 0, 0};
    s.natnet_version = {static_cast<std::uint8_t>(options.version.major), static_cast<std::uint8_t>(options.version.minor), 0, 0};
    s.clock_hz = 1'000'000'000;  // the frames' tick stamps are the host's monotonic ns
    s.data_port = static_cast<std::uint16_t>(local_port(socket) + 1);
    s.multicast = false;
    return s;
  }

  void handle(const std::uint8_t* bytes, std::size_t n, const sockaddr_in& from) {
    NatNetMessage message;
    const auto r = decode_natnet(bytes, n, options.version, message);
    if (!r.ok()) return spdlog::debug("natnet server: ignored a packet from {}: {}", to_string(from), r.error);
    const auto now = monotonic_ns();
    Client* c = find(from);
    if (std::holds_alternative<NatNetConnect>(message)) {
      if (!c) {
        if (clients.size() >= max_clients) return spdlog::warn("natnet server: refused {}: {} clients already", to_string(from), max_clients);
        clients.push_back({from, options.version, now});
        c = &clients.back();
        spdlog::info("natnet server: client {} connected (NatNet {}.{})", to_string(from), c->version.major, c->version.minor);
      }
      c->last_heard_ns = now;
      return send_to(from, encode_natnet(server_info()));
    }
    const auto* other = std::get_if<NatNetOther>(&message);
    if (!other) return;
    if (c) c->last_heard_ns = now;
    switch (other->id) {
      case NatNetId::request_modeldef:
        if (c) c->stale_model = false, c->has_model = true;
        return send_to(from, encode_natnet(model, c ? c->version : options.version));
      case NatNetId::keep_alive: return;
      case NatNetId::disconnect:
        clients.erase(std::remove_if(clients.begin(), clients.end(), [&](const Client& x) { return same_peer(x.address, from); }),
                      clients.end());
        return spdlog::info("natnet server: client {} disconnected", to_string(from));
      case NatNetId::echo_request: {
        auto reply = other->payload;
        const auto t = monotonic_ns();
        reply.insert(reply.end(), reinterpret_cast<const std::uint8_t*>(&t), reinterpret_cast<const std::uint8_t*>(&t) + 8);
        std::vector<std::uint8_t> m{static_cast<std::uint8_t>(NatNetId::echo_response), 0, 0, 0};
        m.insert(m.end(), reply.begin(), reply.end());
        m[2] = static_cast<std::uint8_t>(reply.size());
        m[3] = static_cast<std::uint8_t>(reply.size() >> 8);
        return send_to(from, m);
      }
      case NatNetId::request: {
        const std::string text(other->payload.begin(), std::find(other->payload.begin(), other->payload.end(), 0));
        int major = 0, minor = 0;
        if (c && std::sscanf(text.c_str(), "Bitstream,%d.%d", &major, &minor) == 2 && (major == 3 || major == 4) && minor >= 0) {
          c->version = {major, minor};
          spdlog::info("natnet server: client {} streams NatNet {}.{}", to_string(from), major, minor);
          std::vector<std::uint8_t> ok{static_cast<std::uint8_t>(NatNetId::response), 0, 4, 0, 0, 0, 0, 0};
          return send_to(from, ok);
        }
        return send_to(from, encode_natnet(NatNetId::unrecognized_request));
      }
      default: return;
    }
  }
};

NatNetServer::NatNetServer(NatNetServerOptions options) : impl_(std::make_unique<Impl>()) {
  auto& i = *impl_;
  i.options = std::move(options);
  i.socket = udp_socket(ipv4_address(i.options.bind, i.options.port, "the NatNet server's address"), false);
}

NatNetServer::~NatNetServer() = default;

void NatNetServer::set_subjects(const std::vector<std::pair<std::string, std::vector<std::string>>>& subjects) {
  auto& m = impl_->model;
  m = NatNetModelDef{};
  for (auto& c : impl_->clients) c.stale_model = true;  // their frames say "models changed" until they ask again
  std::int32_t id = first_asset_id;
  for (const auto& [name, markers] : subjects) {
    m.marker_sets.push_back({name, markers});
    NatNetRigidBodyDescription b;
    b.name = name;
    b.id = id++;
    b.markers.assign(markers.size(), NatNetPoint{0, 0, 0});
    b.active_labels.assign(markers.size(), 0);
    b.marker_names = markers;
    m.rigid_bodies.push_back(std::move(b));
  }
  NatNetMarkerSetDescription all{"all", {}};
  for (const auto& [name, markers] : subjects)
    for (const auto& marker : markers) all.markers.push_back(name + "_" + marker);
  m.marker_sets.push_back(std::move(all));
}

void NatNetServer::serve(std::chrono::milliseconds wait) {
  auto& i = *impl_;
  if (wait_readable({i.socket.get()}, wait)[0]) {
    for (int k = 0; k < 256; ++k) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const auto n = ::recvfrom(i.socket.get(), i.buffer.data(), i.buffer.size(), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &len);
      if (n < 0) break;
      i.handle(i.buffer.data(), static_cast<std::size_t>(n), from);
    }
  }
  const auto now = monotonic_ns();
  for (auto it = i.clients.begin(); it != i.clients.end();) {
    if (now - it->last_heard_ns > client_timeout_ns) {
      spdlog::info("natnet server: client {} sent nothing for 10 s; dropped", to_string(it->address));
      it = i.clients.erase(it);
    } else {
      ++it;
    }
  }
}

void NatNetServer::send_frame(const std::vector<MarkerFrame>& subjects, double timestamp_s) {
  auto& i = *impl_;
  if (i.clients.empty() || subjects.empty()) return;
  NatNetFrame f;
  f.frame = static_cast<std::int32_t>(subjects.front().frame_number);
  std::int32_t id = first_asset_id;
  NatNetMarkerSet all{"all", {}};
  for (const auto& s : subjects) {
    NatNetMarkerSet set{s.subject, {}};
    for (std::size_t k = 0; k < s.positions_mm.size(); ++k) {
      const bool seen = k < s.validity.size() && s.validity[k] == MarkerValidity::valid;
      const NatNetPoint p = seen ? world_mm_to_natnet(s.positions_mm[k], i.options.up) : NatNetPoint{0, 0, 0};
      set.markers.push_back(p);
      all.markers.push_back(p);
      if (seen) {
        NatNetLabeledMarker m;
        m.model_id = static_cast<std::uint16_t>(id);
        m.marker_id = static_cast<std::uint16_t>(k + 1);
        m.pos = p;
        m.size = 0.014f;
        m.params = 0x02 | 0x08;  // point-cloud solved, has a model
        f.labeled.push_back(m);
      }
    }
    f.marker_sets.push_back(std::move(set));
    ++id;
  }
  f.marker_sets.push_back(std::move(all));
  if (const auto& tc = subjects.front().timecode) {
    f.timecode = static_cast<std::uint32_t>(tc->hours) << 24 | static_cast<std::uint32_t>(tc->minutes) << 16 |
                 static_cast<std::uint32_t>(tc->seconds) << 8 | tc->frames;
    f.timecode_subframe = tc->subframe;
  }
  f.timestamp_s = timestamp_s;
  f.mid_exposure_ticks = f.data_received_ticks = f.transmit_ticks = monotonic_ns();
  std::vector<std::uint8_t> bytes[2];
  NatNetVersion encoded[2];
  int kinds = 0;
  for (const auto& c : i.clients) {  // one encoding per bitstream version in use
    if (c.stale_model) {
      NatNetFrame changed = f;
      changed.params |= 0x02;
      i.send_to(c.address, encode_natnet(changed, c.version));
      continue;
    }
    int k = 0;
    while (k < kinds && !(encoded[k] == c.version)) ++k;
    if (k == kinds && kinds < 2) {
      encoded[k] = c.version;
      bytes[k] = encode_natnet(f, c.version);
      ++kinds;
    }
    i.send_to(c.address, k < kinds ? bytes[k] : encode_natnet(f, c.version));
  }
}

std::size_t NatNetServer::clients() const noexcept { return impl_->clients.size(); }
std::size_t NatNetServer::ready_clients() const noexcept {
  return static_cast<std::size_t>(std::count_if(impl_->clients.begin(), impl_->clients.end(), [](const auto& c) { return c.has_model; }));
}
std::uint16_t NatNetServer::port() const noexcept { return local_port(impl_->socket); }

}  // namespace usolver
