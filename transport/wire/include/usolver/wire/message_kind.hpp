#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace usolver {

/// The wire message kinds, told apart by their flatbuffers file identifier.
enum class MessageKind { unknown, marker_frame, skeleton_definition, pose_frame, status };

/// The kind named by a buffer's file identifier (bytes 4..7); unknown for short or foreign data.
MessageKind identify(const void* data, std::size_t size) noexcept;

std::string_view to_string(MessageKind kind) noexcept;

/// ZeroMQ topic of a message: "<kind>/<subject>", e.g. "pose/Bastian". Subscribing to
/// topic_prefix(kind) receives that kind for every subject.
std::string topic(MessageKind kind, std::string_view subject);
std::string topic_prefix(MessageKind kind);

}  // namespace usolver
