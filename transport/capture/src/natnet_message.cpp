#include "usolver/capture/natnet_message.hpp"

#include <cstring>
#include <stdexcept>

#include "byte_reader.hpp"

namespace usolver {

using capture_detail::ByteReader;
using capture_detail::ByteWriter;

namespace {

constexpr std::size_t header_bytes = 4;
constexpr std::size_t rigid_body_bytes = 38;  // id, pos, quat, error, params (3.0+)
constexpr std::size_t labeled_marker_bytes = 26;

NatNetPoint read_point(ByteReader& r) {
  NatNetPoint p;
  for (auto& v : p) v = r.read<float>();
  return p;
}
void write_point(ByteWriter& w, const NatNetPoint& p) {
  for (const float v : p) w.write(v);
}

NatNetRigidBody read_rigid_body(ByteReader& r) {
  NatNetRigidBody b;
  b.id = r.read<std::int32_t>();
  b.pos = read_point(r);
  for (auto& q : b.quat) q = r.read<float>();
  b.error = r.read<float>();
  b.valid = r.read<std::int16_t>() & 0x01;
  return b;
}
void write_rigid_body(ByteWriter& w, const NatNetRigidBody& b) {
  w.write(b.id);
  write_point(w, b.pos);
  for (const float q : b.quat) w.write(q);
  w.write(b.error);
  w.write<std::int16_t>(b.valid ? 1 : 0);
}

std::vector<NatNetDevice> read_devices(ByteReader& r, std::uint32_t n) {
  std::vector<NatNetDevice> out(n);
  for (auto& d : out) {
    d.id = r.read<std::int32_t>();
    d.channels.resize(r.count(4));
    for (auto& c : d.channels) {
      c.resize(r.count(4));
      for (auto& v : c) v = r.read<float>();
    }
  }
  return out;
}
void write_devices(ByteWriter& w, const std::vector<NatNetDevice>& devices) {
  for (const auto& d : devices) {
    w.write(d.id);
    w.write(static_cast<std::int32_t>(d.channels.size()));
    for (const auto& c : d.channels) {
      w.write(static_cast<std::int32_t>(c.size()));
      for (const float v : c) w.write(v);
    }
  }
}

// One frame section: its count, then (4.1+) its size in bytes, then `body` reads the items. The
// size must agree with what was read; a section this decoder does not read (assets) is skipped
// by its size.
template <typename Body>
std::string read_section(ByteReader& r, NatNetVersion v, std::size_t min_item_bytes, const char* name, Body body) {
  const auto n = r.count(min_item_bytes);
  std::int32_t size = -1;
  if (v.has_section_sizes()) {
    size = r.read<std::int32_t>();
    if (!r.ok() || size < 0 || static_cast<std::size_t>(size) > r.remaining())
      return std::string("the ") + name + " section's size does not fit the frame";
  }
  const auto start = r.position();
  body(n);
  if (!r.ok()) return std::string("the ") + name + " section runs past the end of the frame";
  if (size >= 0 && r.position() - start != static_cast<std::size_t>(size))
    return std::string("the ") + name + " section is " + std::to_string(r.position() - start) + " bytes, its size says " +
           std::to_string(size);
  return {};
}

template <typename Body>
void write_section(ByteWriter& w, NatNetVersion v, std::size_t n, Body body) {
  w.write(static_cast<std::int32_t>(n));
  const auto size_at = v.has_section_sizes() ? w.placeholder() : 0;
  const auto start = w.size();
  body();
  if (v.has_section_sizes()) w.patch(size_at, static_cast<std::int32_t>(w.size() - start));
}

std::string read_frame(ByteReader& r, NatNetVersion v, NatNetFrame& f) {
  f = NatNetFrame{};
  f.frame = r.read<std::int32_t>();
  std::string e = read_section(r, v, 5, "marker set", [&](std::uint32_t n) {
    f.marker_sets.resize(n);
    for (auto& s : f.marker_sets) {
      s.name = r.cstring();
      s.markers.resize(r.count(12));
      for (auto& p : s.markers) p = read_point(r);
    }
  });
  if (e.empty()) e = read_section(r, v, 12, "unlabeled marker", [&](std::uint32_t n) {
    f.unlabeled.resize(n);
    for (auto& p : f.unlabeled) p = read_point(r);
  });
  if (e.empty()) e = read_section(r, v, rigid_body_bytes, "rigid body", [&](std::uint32_t n) {
    f.rigid_bodies.resize(n);
    for (auto& b : f.rigid_bodies) b = read_rigid_body(r);
  });
  if (e.empty()) e = read_section(r, v, 8, "skeleton", [&](std::uint32_t n) {
    f.skeletons.resize(n);
    for (auto& s : f.skeletons) {
      s.id = r.read<std::int32_t>();
      s.bones.resize(r.count(rigid_body_bytes));
      for (auto& b : s.bones) b = read_rigid_body(r);
    }
  });
  if (e.empty() && v.has_section_sizes()) {  // assets (Motive 3.1+): skipped by their size
    r.count(0);
    const auto size = r.read<std::int32_t>();
    if (!r.ok() || size < 0 || !r.skip(static_cast<std::size_t>(size))) e = "the asset section runs past the end of the frame";
  }
  if (e.empty()) e = read_section(r, v, labeled_marker_bytes, "labeled marker", [&](std::uint32_t n) {
    f.labeled.resize(n);
    for (auto& m : f.labeled) {
      const auto id = r.read<std::uint32_t>();
      m.model_id = static_cast<std::uint16_t>(id >> 16);
      m.marker_id = static_cast<std::uint16_t>(id & 0xffff);
      m.pos = read_point(r);
      m.size = r.read<float>();
      m.params = r.read<std::uint16_t>();
      m.residual = r.read<float>();
    }
  });
  if (e.empty()) e = read_section(r, v, 8, "force plate", [&](std::uint32_t n) { f.force_plates = read_devices(r, n); });
  if (e.empty()) e = read_section(r, v, 8, "device", [&](std::uint32_t n) { f.devices = read_devices(r, n); });
  if (!e.empty()) return e;
  f.timecode = r.read<std::uint32_t>();
  f.timecode_subframe = r.read<std::uint32_t>();
  f.timestamp_s = r.read<double>();
  f.mid_exposure_ticks = r.read<std::uint64_t>();
  f.data_received_ticks = r.read<std::uint64_t>();
  f.transmit_ticks = r.read<std::uint64_t>();
  if (v.has_section_sizes()) {
    f.precision_s = r.read<std::uint32_t>();
    f.precision_fraction = r.read<std::uint32_t>();
  }
  f.params = r.read<std::int16_t>();
  r.read<std::int32_t>();  // end of data
  return r.ok() ? std::string() : "the frame's timing suffix is cut off";
}

NatNetRigidBodyDescription read_rigid_body_description(ByteReader& r, NatNetVersion v) {
  NatNetRigidBodyDescription d;
  d.name = r.cstring();
  d.id = r.read<std::int32_t>();
  d.parent = r.read<std::int32_t>();
  d.offset = read_point(r);
  const auto n = r.count(16);
  d.markers.resize(n);
  for (auto& p : d.markers) p = read_point(r);
  d.active_labels.resize(n);
  for (auto& l : d.active_labels) l = r.read<std::int32_t>();
  if (v.major >= 4) {
    d.marker_names.resize(n);
    for (auto& s : d.marker_names) s = r.cstring();
  }
  return d;
}
void write_rigid_body_description(ByteWriter& w, const NatNetRigidBodyDescription& d, NatNetVersion v) {
  w.cstring(d.name);
  w.write(d.id);
  w.write(d.parent);
  write_point(w, d.offset);
  w.write(static_cast<std::int32_t>(d.markers.size()));
  for (const auto& p : d.markers) write_point(w, p);
  for (std::size_t i = 0; i < d.markers.size(); ++i) w.write<std::int32_t>(i < d.active_labels.size() ? d.active_labels[i] : 0);
  if (v.major >= 4)
    for (std::size_t i = 0; i < d.markers.size(); ++i) w.cstring(i < d.marker_names.size() ? d.marker_names[i] : "");
}

std::string read_modeldef(ByteReader& r, NatNetVersion v, NatNetModelDef& m) {
  m = NatNetModelDef{};
  const auto n = r.count(4);
  for (std::uint32_t i = 0; i < n && r.ok(); ++i) {
    const auto type = r.read<std::int32_t>();
    switch (type) {
      case 0: {
        NatNetMarkerSetDescription s;
        s.name = r.cstring();
        s.markers.resize(r.count(1));
        for (auto& name : s.markers) name = r.cstring();
        m.marker_sets.push_back(std::move(s));
        break;
      }
      case 1: m.rigid_bodies.push_back(read_rigid_body_description(r, v)); break;
      case 2: {
        NatNetSkeletonDescription s;
        s.name = r.cstring();
        s.id = r.read<std::int32_t>();
        const auto bones = r.count(24);
        for (std::uint32_t b = 0; b < bones && r.ok(); ++b) s.bones.push_back(read_rigid_body_description(r, v));
        m.skeletons.push_back(std::move(s));
        break;
      }
      case 3:  // a force plate (3.0+): read past, nothing a marker solver needs
        r.read<std::int32_t>();
        r.cstring();
        r.skip(4 * (2 + 3 + 12 * 12 + 4 * 3 + 2));  // size, origin, calibration matrix, corners, plate and channel data type
        for (std::uint32_t c = r.count(1); c > 0 && r.ok(); --c) r.cstring();
        ++m.other_descriptions;
        break;
      case 4:  // a device (3.0+)
        r.read<std::int32_t>();
        r.cstring();
        r.cstring();
        r.skip(8);  // device type, channel data type
        for (std::uint32_t c = r.count(1); c > 0 && r.ok(); --c) r.cstring();
        ++m.other_descriptions;
        break;
      case 5:  // a camera
        r.cstring();
        r.skip(12 + 16);
        ++m.other_descriptions;
        break;
      default:
        // Assets (Motive 3.1) and later types: with no size to skip them by, the rest cannot be read.
        if (r.ok()) return "description " + std::to_string(i + 1) + " of " + std::to_string(n) + " has type " +
                           std::to_string(type) + ", which this decoder cannot skip (marker sets, rigid bodies, skeletons, "
                           "force plates, devices and cameras are read)";
    }
  }
  return r.ok() ? std::string() : "the model definition runs past the end of the message";
}

std::string read_server_info(ByteReader& r, NatNetServerInfo& s) {
  s = NatNetServerInfo{};
  s.application = r.fixed_string(256);
  for (auto& b : s.app_version) b = r.read<std::uint8_t>();
  for (auto& b : s.natnet_version) b = r.read<std::uint8_t>();
  if (r.remaining() > 0) {  // 3.0+: the clock and the data channel
    s.clock_hz = r.read<std::uint64_t>();
    s.data_port = r.read<std::uint16_t>();
    s.multicast = r.read<std::uint8_t>() != 0;
    for (auto& b : s.multicast_group) b = r.read<std::uint8_t>();
  }
  return r.ok() ? std::string() : "the server info is cut off";
}

std::string read_connect(ByteReader& r, NatNetConnect& c) {
  c = NatNetConnect{};
  c.client = r.fixed_string(std::min<std::size_t>(256, r.remaining()));
  if (r.remaining() >= 8) {
    r.skip(4);  // the client's own version
    for (auto& b : c.version) b = r.read<std::uint8_t>();
  }
  r.skip(r.remaining());  // later SDKs append connection options
  return {};
}

void write_header(std::vector<std::uint8_t>& out, NatNetId id) {
  ByteWriter w(out);
  w.write(static_cast<std::uint16_t>(id));
  w.write<std::uint16_t>(0);
}
std::vector<std::uint8_t> finish(std::vector<std::uint8_t> out) {
  if (out.size() - header_bytes > 0xffff)
    throw std::length_error("a NatNet message holds at most 65535 payload bytes, this one needs " + std::to_string(out.size() - header_bytes));
  const auto payload = static_cast<std::uint16_t>(out.size() - header_bytes);
  std::memcpy(out.data() + 2, &payload, 2);
  return out;
}

}  // namespace

NatNetDecodeResult decode_natnet(const std::uint8_t* data, std::size_t size, NatNetVersion version, NatNetMessage& out) {
  if (size < header_bytes) return {"a " + std::to_string(size) + "-byte datagram is shorter than a NatNet header", 0};
  ByteReader header(data, size);
  const auto id = header.read<std::uint16_t>();
  const auto payload = header.read<std::uint16_t>();
  if (payload != size - header_bytes)
    return {"the header says " + std::to_string(payload) + " payload bytes, the datagram holds " + std::to_string(size - header_bytes), 0};
  ByteReader r(data + header_bytes, payload);
  std::string error;
  switch (static_cast<NatNetId>(id)) {
    case NatNetId::frame:
      if (version.major < 3) return {"NatNet " + std::to_string(version.major) + "." + std::to_string(version.minor) +
                                     " frames are not supported (3.0 and later are)", 0};
      error = read_frame(r, version, out.emplace<NatNetFrame>());
      break;
    case NatNetId::modeldef: error = read_modeldef(r, version, out.emplace<NatNetModelDef>()); break;
    case NatNetId::server_info: error = read_server_info(r, out.emplace<NatNetServerInfo>()); break;
    case NatNetId::connect:
    case NatNetId::discovery: error = read_connect(r, out.emplace<NatNetConnect>()); break;
    case NatNetId::request: case NatNetId::response: case NatNetId::request_modeldef: case NatNetId::request_frame:
    case NatNetId::message_string: case NatNetId::disconnect: case NatNetId::keep_alive:
    case NatNetId::disconnect_by_timeout: case NatNetId::echo_request: case NatNetId::echo_response:
    case NatNetId::unrecognized_request: {
      auto& other = out.emplace<NatNetOther>();
      other.id = static_cast<NatNetId>(id);
      other.payload.assign(data + header_bytes, data + size);
      r.skip(payload);
      break;
    }
    default: return {"unknown NatNet message id " + std::to_string(id), 0};
  }
  if (!error.empty()) return {std::string(to_string(static_cast<NatNetId>(id))) + ": " + error, 0};
  if (r.remaining() != 0)
    return {std::string(to_string(static_cast<NatNetId>(id))) + ": " + std::to_string(r.remaining()) +
                " bytes left over after the message",
            0};
  return {{}, size};
}

std::vector<std::uint8_t> encode_natnet(const NatNetFrame& f, NatNetVersion v) {
  std::vector<std::uint8_t> out;
  write_header(out, NatNetId::frame);
  ByteWriter w(out);
  w.write(f.frame);
  write_section(w, v, f.marker_sets.size(), [&] {
    for (const auto& s : f.marker_sets) {
      w.cstring(s.name);
      w.write(static_cast<std::int32_t>(s.markers.size()));
      for (const auto& p : s.markers) write_point(w, p);
    }
  });
  write_section(w, v, f.unlabeled.size(), [&] {
    for (const auto& p : f.unlabeled) write_point(w, p);
  });
  write_section(w, v, f.rigid_bodies.size(), [&] {
    for (const auto& b : f.rigid_bodies) write_rigid_body(w, b);
  });
  write_section(w, v, f.skeletons.size(), [&] {
    for (const auto& s : f.skeletons) {
      w.write(s.id);
      w.write(static_cast<std::int32_t>(s.bones.size()));
      for (const auto& b : s.bones) write_rigid_body(w, b);
    }
  });
  if (v.has_section_sizes()) write_section(w, v, 0, [] {});  // no assets
  write_section(w, v, f.labeled.size(), [&] {
    for (const auto& m : f.labeled) {
      w.write((static_cast<std::uint32_t>(m.model_id) << 16) | m.marker_id);
      write_point(w, m.pos);
      w.write(m.size);
      w.write(m.params);
      w.write(m.residual);
    }
  });
  write_section(w, v, f.force_plates.size(), [&] { write_devices(w, f.force_plates); });
  write_section(w, v, f.devices.size(), [&] { write_devices(w, f.devices); });
  w.write(f.timecode);
  w.write(f.timecode_subframe);
  w.write(f.timestamp_s);
  w.write(f.mid_exposure_ticks);
  w.write(f.data_received_ticks);
  w.write(f.transmit_ticks);
  if (v.has_section_sizes()) {
    w.write(f.precision_s);
    w.write(f.precision_fraction);
  }
  w.write(f.params);
  w.write<std::int32_t>(0);
  return finish(std::move(out));
}

std::vector<std::uint8_t> encode_natnet(const NatNetModelDef& m, NatNetVersion v) {
  std::vector<std::uint8_t> out;
  write_header(out, NatNetId::modeldef);
  ByteWriter w(out);
  w.write(static_cast<std::int32_t>(m.marker_sets.size() + m.rigid_bodies.size() + m.skeletons.size()));
  for (const auto& s : m.marker_sets) {
    w.write<std::int32_t>(0);
    w.cstring(s.name);
    w.write(static_cast<std::int32_t>(s.markers.size()));
    for (const auto& name : s.markers) w.cstring(name);
  }
  for (const auto& b : m.rigid_bodies) {
    w.write<std::int32_t>(1);
    write_rigid_body_description(w, b, v);
  }
  for (const auto& s : m.skeletons) {
    w.write<std::int32_t>(2);
    w.cstring(s.name);
    w.write(s.id);
    w.write(static_cast<std::int32_t>(s.bones.size()));
    for (const auto& b : s.bones) write_rigid_body_description(w, b, v);
  }
  return finish(std::move(out));
}

std::vector<std::uint8_t> encode_natnet(const NatNetServerInfo& s) {
  std::vector<std::uint8_t> out;
  write_header(out, NatNetId::server_info);
  ByteWriter w(out);
  w.fixed_string(s.application, 256);
  for (const auto b : s.app_version) w.write(b);
  for (const auto b : s.natnet_version) w.write(b);
  w.write(s.clock_hz);
  w.write(s.data_port);
  w.write<std::uint8_t>(s.multicast ? 1 : 0);
  for (const auto b : s.multicast_group) w.write(b);
  return finish(std::move(out));
}

std::vector<std::uint8_t> encode_natnet(NatNetId id, const NatNetConnect& c) {
  std::vector<std::uint8_t> out;
  write_header(out, id);
  ByteWriter w(out);
  w.fixed_string(c.client, 256);
  for (const auto b : c.version) w.write(b);  // the client's own version: the one it asks for
  for (const auto b : c.version) w.write(b);
  return finish(std::move(out));
}

std::vector<std::uint8_t> encode_natnet(NatNetId id, std::string_view text) {
  std::vector<std::uint8_t> out;
  write_header(out, id);
  if (!text.empty()) ByteWriter(out).cstring(text);
  return finish(std::move(out));
}

std::string_view to_string(NatNetId id) noexcept {
  switch (id) {
    case NatNetId::connect: return "CONNECT";
    case NatNetId::server_info: return "SERVERINFO";
    case NatNetId::request: return "REQUEST";
    case NatNetId::response: return "RESPONSE";
    case NatNetId::request_modeldef: return "REQUEST_MODELDEF";
    case NatNetId::modeldef: return "MODELDEF";
    case NatNetId::request_frame: return "REQUEST_FRAMEOFDATA";
    case NatNetId::frame: return "FRAMEOFDATA";
    case NatNetId::message_string: return "MESSAGESTRING";
    case NatNetId::disconnect: return "DISCONNECT";
    case NatNetId::keep_alive: return "KEEPALIVE";
    case NatNetId::disconnect_by_timeout: return "DISCONNECTBYTIMEOUT";
    case NatNetId::echo_request: return "ECHOREQUEST";
    case NatNetId::echo_response: return "ECHORESPONSE";
    case NatNetId::discovery: return "DISCOVERY";
    case NatNetId::unrecognized_request: return "UNRECOGNIZED_REQUEST";
  }
  return "unknown";
}

}  // namespace usolver
