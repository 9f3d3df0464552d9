// usolver-ingest: capture systems' traffic, decoded. `dump FILE` decodes every NatNet message
// of a packet capture (pcap or pcapng, UDP over IPv4), as text or one JSON object per line.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "usolver/capture/natnet_message.hpp"
#include "usolver/capture/packet_capture.hpp"
#include "usolver/tools/tool_main.hpp"

namespace {
using namespace usolver;
using nlohmann::json;

json point(const NatNetPoint& p) { return json::array({p[0], p[1], p[2]}); }

// The keys are an interface (issue 31): keep them as they are.
json frame_json(const NatNetFrame& f) {
  json sets = json::array(), unlabeled = json::array(), bodies = json::array(), labeled = json::array();
  for (const auto& s : f.marker_sets) {
    json markers = json::array();
    for (const auto& p : s.markers) markers.push_back(point(p));
    sets.push_back({{"name", s.name}, {"markers", markers}});
  }
  for (const auto& p : f.unlabeled) unlabeled.push_back(point(p));
  for (const auto& b : f.rigid_bodies)
    bodies.push_back({{"id", b.id}, {"pos", point(b.pos)}, {"quat", {b.quat[0], b.quat[1], b.quat[2], b.quat[3]}},
                      {"error", b.error}, {"valid", b.valid}});
  for (const auto& m : f.labeled)
    labeled.push_back({{"model_id", m.model_id}, {"marker_id", m.marker_id}, {"pos", point(m.pos)}, {"size", m.size},
                       {"occluded", m.occluded()}, {"pc_solved", m.pc_solved()}, {"model_solved", m.model_solved()}});
  return {{"type", "frame"}, {"frame", f.frame}, {"timestamp_s", f.timestamp_s}, {"marker_sets", sets},
          {"unlabeled", unlabeled}, {"rigid_bodies", bodies}, {"labeled", labeled}};
}

json modeldef_json(const NatNetModelDef& m) {
  json sets = json::array(), bodies = json::array();
  for (const auto& s : m.marker_sets) sets.push_back({{"name", s.name}, {"markers", s.markers}});
  for (const auto& b : m.rigid_bodies) bodies.push_back({{"id", b.id}, {"name", b.name}, {"parent", b.parent}});
  return {{"type", "modeldef"}, {"marker_sets", sets}, {"rigid_bodies", bodies}};
}

std::string version_text(const std::array<std::uint8_t, 4>& v) {
  return std::to_string(v[0]) + "." + std::to_string(v[1]) + "." + std::to_string(v[2]) + "." + std::to_string(v[3]);
}

json other_json(const NatNetMessage& message) {
  if (const auto* s = std::get_if<NatNetServerInfo>(&message))
    return {{"type", "serverinfo"}, {"application", s->application}, {"app_version", version_text(s->app_version)},
            {"natnet_version", version_text(s->natnet_version)}, {"clock_hz", s->clock_hz}, {"data_port", s->data_port},
            {"multicast", s->multicast}, {"multicast_group", to_string(s->multicast_group)}};
  if (const auto* c = std::get_if<NatNetConnect>(&message))
    return {{"type", "connect"}, {"client", c->client}, {"natnet_version", version_text(c->version)}};
  const auto& o = std::get<NatNetOther>(message);
  std::string name(to_string(o.id));
  for (auto& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return {{"type", name}, {"bytes", o.payload.size()}};
}

std::string summary(const NatNetMessage& message) {
  if (const auto* f = std::get_if<NatNetFrame>(&message)) {
    std::size_t set_markers = 0;
    for (const auto& s : f->marker_sets) set_markers += s.markers.size();
    return fmt::format("FRAMEOFDATA frame {} at {:.4f} s: {} marker sets ({} markers), {} unlabeled, {} rigid bodies, {} skeletons, "
                       "{} labeled markers", f->frame, f->timestamp_s, f->marker_sets.size(), set_markers, f->unlabeled.size(),
                       f->rigid_bodies.size(), f->skeletons.size(), f->labeled.size());
  }
  if (const auto* m = std::get_if<NatNetModelDef>(&message)) {
    std::string sets;
    for (const auto& s : m->marker_sets) sets += fmt::format("{}{} ({} markers)", sets.empty() ? "" : ", ", s.name, s.markers.size());
    return fmt::format("MODELDEF: marker sets {}; {} rigid bodies, {} skeletons", sets.empty() ? "none" : sets, m->rigid_bodies.size(),
                       m->skeletons.size());
  }
  return other_json(message).dump();
}

int dump(const std::string& path, bool as_json, const std::string& version_flag) {
  const auto capture = read_packet_capture(path);
  NatNetVersion version;
  bool version_given = false;
  if (!version_flag.empty()) {
    if (std::sscanf(version_flag.c_str(), "%d.%d", &version.major, &version.minor) != 2)
      throw BadInputError("--natnet-version: expected X.Y, e.g. 3.0, got '" + version_flag + "'");
    version_given = true;
  }
  std::uint64_t decoded = 0, bad = 0;
  for (std::size_t i = 0; i < capture.datagrams.size(); ++i) {
    const auto& d = capture.datagrams[i];
    NatNetMessage message;
    const auto r = decode_natnet(d.payload.data(), d.payload.size(), version, message);
    if (!r.ok()) {
      if (++bad <= 20)
        spdlog::warn("{}: datagram {} ({}:{} -> {}:{}, {} bytes) is not NatNet: {}", path, i + 1, to_string(d.src), d.src_port,
                   to_string(d.dst), d.dst_port, d.payload.size(), r.error);
      continue;
    }
    ++decoded;
    if (const auto* s = std::get_if<NatNetServerInfo>(&message); s && !version_given)
      version = {s->natnet_version[0], s->natnet_version[1]};  // frames from here on are in the server's bitstream
    if (as_json) {
      json j;
      if (const auto* f = std::get_if<NatNetFrame>(&message)) j = frame_json(*f);
      else if (const auto* m = std::get_if<NatNetModelDef>(&message)) j = modeldef_json(*m);
      else j = other_json(message);
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%s:%u -> %s:%u  %s\n", to_string(d.src).c_str(), d.src_port, to_string(d.dst).c_str(), d.dst_port,
                  summary(message).c_str());
    }
  }
  spdlog::info("{}: {} packets, {} UDP datagrams: {} NatNet messages decoded, {} not NatNet; {} other packets, {} fragments, "
               "{} truncated skipped", path, capture.packets, capture.datagrams.size(), decoded, bad, capture.not_udp,
               capture.fragments, capture.truncated);
  if (decoded == 0) throw BadInputError(path + ": no NatNet message in the capture");
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Capture systems' traffic, decoded.", "usolver-ingest"};
  app.require_subcommand(1);
  auto* dump_cmd = app.add_subcommand("dump", "decode every NatNet message of a packet capture (pcap or pcapng, UDP over IPv4)");
  std::string file, version;
  bool as_json = false;
  dump_cmd->add_option("file", file, "the capture (tcpdump -w, Wireshark)")->required()->check(CLI::ExistingFile);
  dump_cmd->add_flag("--json", as_json, "one JSON object per line, in the source's units (metres for Motive), in capture order");
  dump_cmd->add_option("--natnet-version", version, "read frames as this bitstream (default: the SERVERINFO's, else 3.0)");
  return tool_main(app, argc, argv, [&] { return dump(file, as_json, version); });
}
