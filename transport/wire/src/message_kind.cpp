#include "usolver/wire/message_kind.hpp"

#include <cstring>

namespace usolver {
namespace {
struct KindInfo {
  MessageKind kind;
  const char* identifier;  // flatbuffers file_identifier of the schema
  const char* name;        // topic prefix
};
constexpr KindInfo kinds[] = {
    {MessageKind::marker_frame, "UMKF", "marker"},
    {MessageKind::skeleton_definition, "USKD", "skeleton"},
    {MessageKind::pose_frame, "UPSF", "pose"},
    {MessageKind::status, "USTS", "status"},
};
}  // namespace

MessageKind identify(const void* data, std::size_t size) noexcept {
  if (!data || size < 8) return MessageKind::unknown;
  const char* id = static_cast<const char*>(data) + 4;
  for (const auto& k : kinds)
    if (std::memcmp(id, k.identifier, 4) == 0) return k.kind;
  return MessageKind::unknown;
}

std::string_view to_string(MessageKind kind) noexcept {
  for (const auto& k : kinds)
    if (k.kind == kind) return k.name;
  return "unknown";
}

std::string topic_prefix(MessageKind kind) { return std::string(to_string(kind)) + "/"; }

std::string topic(MessageKind kind, std::string_view subject) {
  return topic_prefix(kind).append(subject);
}

}  // namespace usolver
