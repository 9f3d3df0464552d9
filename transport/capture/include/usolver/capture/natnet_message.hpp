#pragma once
// OptiTrack NatNet messages (Motive's streaming protocol, NatNet 3.0 to 4.x): their types and
// a decoder and encoder for each. Positions stay in the source's units and axes (metres, Motive's
// frame); natnet_subjects.hpp turns them into MarkerFrames. Wire facts: docs/capture-systems.md.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace usolver {

/// NatNet message ids (the uint16 at the start of every message).
enum class NatNetId : std::uint16_t {
  connect = 0, server_info = 1, request = 2, response = 3, request_modeldef = 4, modeldef = 5,
  request_frame = 6, frame = 7, message_string = 8, disconnect = 9, keep_alive = 10,
  disconnect_by_timeout = 11, echo_request = 12, echo_response = 13, discovery = 14, unrecognized_request = 100,
};

/// The bitstream version frames and model definitions are laid out in.
struct NatNetVersion {
  int major = 3, minor = 0;
  /// 4.1 and later: each frame section's count is followed by its size in bytes.
  bool has_section_sizes() const noexcept { return major > 4 || (major == 4 && minor >= 1); }
  friend bool operator==(NatNetVersion a, NatNetVersion b) { return a.major == b.major && a.minor == b.minor; }
};

using NatNetPoint = std::array<float, 3>;  ///< x, y, z in the source's units (Motive: metres)

struct NatNetMarkerSet {
  std::string name;
  std::vector<NatNetPoint> markers;
};
struct NatNetRigidBody {
  std::int32_t id = 0;
  NatNetPoint pos{};
  std::array<float, 4> quat{0, 0, 0, 1};  ///< qx, qy, qz, qw
  float error = 0;                        ///< mean marker error, source units
  bool valid = false;                     ///< tracked this frame
};
struct NatNetSkeleton {
  std::int32_t id = 0;
  std::vector<NatNetRigidBody> bones;
};
struct NatNetLabeledMarker {
  std::uint16_t model_id = 0, marker_id = 0;  ///< the two halves of NatNet's int32 marker id
  NatNetPoint pos{};
  float size = 0;
  std::uint16_t params = 0;  ///< 0x01 occluded, 0x02 point-cloud solved, 0x04 model solved, ...
  float residual = 0;
  bool occluded() const noexcept { return params & 0x01; }
  bool pc_solved() const noexcept { return params & 0x02; }
  bool model_solved() const noexcept { return params & 0x04; }
};
/// A force plate's or a device's channels, each a run of samples.
struct NatNetDevice {
  std::int32_t id = 0;
  std::vector<std::vector<float>> channels;
};

struct NatNetFrame {
  std::int32_t frame = 0;
  std::vector<NatNetMarkerSet> marker_sets;
  std::vector<NatNetPoint> unlabeled;  ///< the legacy "other markers"
  std::vector<NatNetRigidBody> rigid_bodies;
  std::vector<NatNetSkeleton> skeletons;
  std::vector<NatNetLabeledMarker> labeled;
  std::vector<NatNetDevice> force_plates, devices;
  std::uint32_t timecode = 0, timecode_subframe = 0;  ///< SMPTE, packed as Motive packs it
  double timestamp_s = 0;                             ///< Motive's software clock, s
  std::uint64_t mid_exposure_ticks = 0, data_received_ticks = 0, transmit_ticks = 0;  ///< server clock ticks
  std::uint32_t precision_s = 0, precision_fraction = 0;  ///< 4.1+
  std::int16_t params = 0;  ///< 0x01 recording, 0x02 tracked models changed
  bool models_changed() const noexcept { return params & 0x02; }
};

struct NatNetMarkerSetDescription {
  std::string name;
  std::vector<std::string> markers;
};
struct NatNetRigidBodyDescription {
  std::string name;
  std::int32_t id = 0, parent = -1;
  NatNetPoint offset{};
  std::vector<NatNetPoint> markers;       ///< 3.0+
  std::vector<std::int32_t> active_labels;
  std::vector<std::string> marker_names;  ///< 4.0+
};
struct NatNetSkeletonDescription {
  std::string name;
  std::int32_t id = 0;
  std::vector<NatNetRigidBodyDescription> bones;
};
struct NatNetModelDef {
  std::vector<NatNetMarkerSetDescription> marker_sets;
  std::vector<NatNetRigidBodyDescription> rigid_bodies;
  std::vector<NatNetSkeletonDescription> skeletons;
  std::uint32_t other_descriptions = 0;  ///< force plates, devices, cameras: read past and counted, not kept
};

struct NatNetServerInfo {
  std::string application;
  std::array<std::uint8_t, 4> app_version{}, natnet_version{};
  std::uint64_t clock_hz = 0;  ///< the frequency of the frames' tick timestamps
  std::uint16_t data_port = 1511;
  bool multicast = false;
  std::array<std::uint8_t, 4> multicast_group{};
};

/// A CONNECT or DISCOVERY: the client's name and the NatNet version it asks for.
struct NatNetConnect {
  std::string client;
  std::array<std::uint8_t, 4> version{};
};

/// A message with a payload this library does not take apart (requests, responses, echoes,
/// keep-alives, strings): its id and raw payload.
struct NatNetOther {
  NatNetId id{};
  std::vector<std::uint8_t> payload;
};

using NatNetMessage = std::variant<NatNetFrame, NatNetModelDef, NatNetServerInfo, NatNetConnect, NatNetOther>;

/// Why a datagram is not a NatNet message; "" when it is.
struct NatNetDecodeResult {
  std::string error;
  std::size_t consumed = 0;  ///< bytes the message took, header included
  bool ok() const noexcept { return error.empty(); }
};

/// Decodes one NatNet message (one UDP datagram). The header's payload size must match the
/// datagram and every byte must be consumed. Frames and model definitions are read as `version`.
NatNetDecodeResult decode_natnet(const std::uint8_t* data, std::size_t size, NatNetVersion version, NatNetMessage& out);

/// Encoders: each returns a whole message, header included.
std::vector<std::uint8_t> encode_natnet(const NatNetFrame& frame, NatNetVersion version);
std::vector<std::uint8_t> encode_natnet(const NatNetModelDef& modeldef, NatNetVersion version);
std::vector<std::uint8_t> encode_natnet(const NatNetServerInfo& info);
std::vector<std::uint8_t> encode_natnet(NatNetId id, const NatNetConnect& connect);
std::vector<std::uint8_t> encode_natnet(NatNetId id, std::string_view text_payload = {});

std::string_view to_string(NatNetId id) noexcept;

}  // namespace usolver
