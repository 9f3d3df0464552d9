#include "usolver/replay/recording.hpp"

#include <cstring>

#include "usolver/core/errors.hpp"

namespace usolver {
namespace {
constexpr char magic[8] = {'U', 'S', 'O', 'L', 'V', 'R', 'E', 'C'};
constexpr std::uint32_t format_version = 1;
constexpr std::uint32_t max_part = 64u << 20;  // 64 MiB: anything larger is damage, not a message

template <typename T>
void put(std::ofstream& out, T v) {
  unsigned char b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
  out.write(reinterpret_cast<const char*>(b), sizeof b);
}

template <typename T>
T get(const unsigned char* b) {
  T v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(b[i]) << (8 * i);
  return v;
}
}  // namespace

RecordingWriter::RecordingWriter(const std::string& path) : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw BadInputError(path + ": cannot create recording");
  out_.write(magic, sizeof magic);
  put(out_, format_version);
}

void RecordingWriter::write(const RecordedMessage& m) {
  put(out_, m.receive_time_ns);
  put(out_, static_cast<std::uint32_t>(m.topic.size()));
  put(out_, static_cast<std::uint32_t>(m.payload.size()));
  out_.write(m.topic.data(), static_cast<std::streamsize>(m.topic.size()));
  out_.write(reinterpret_cast<const char*>(m.payload.data()), static_cast<std::streamsize>(m.payload.size()));
  if (!out_) throw std::runtime_error(path_ + ": write failed (disk full?)");
  ++count_;
}

void RecordingWriter::flush() { out_.flush(); }

RecordingReader::RecordingReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw BadInputError(path + ": cannot open recording");
  unsigned char head[12];
  if (!in_.read(reinterpret_cast<char*>(head), sizeof head) || std::memcmp(head, magic, 8) != 0)
    throw BadInputError(path + ": not a usolver recording (expected the magic USOLVREC)");
  const auto version = get<std::uint32_t>(head + 8);
  if (version != format_version)
    throw BadInputError(path + ": recording format version " + std::to_string(version) + ", expected " +
                        std::to_string(format_version));
  offset_ = sizeof head;
  in_.seekg(0, std::ios::end);
  size_ = static_cast<std::uint64_t>(in_.tellg());
  in_.seekg(static_cast<std::streamoff>(offset_));
}

bool RecordingReader::next(RecordedMessage& out) {
  unsigned char head[16];
  in_.read(reinterpret_cast<char*>(head), sizeof head);
  if (in_.gcount() == 0) return false;
  auto cut = [&] {
    truncated_tail_ = true;
    return false;
  };
  if (in_.gcount() < static_cast<std::streamsize>(sizeof head)) return cut();
  out.receive_time_ns = get<std::uint64_t>(head);
  const auto topic_size = get<std::uint32_t>(head + 8);
  const auto payload_size = get<std::uint32_t>(head + 12);
  if (topic_size > max_part || payload_size > max_part)
    throw BadInputError(path_ + ": damaged recording at byte " + std::to_string(offset_) + " (message of " +
                        std::to_string(payload_size) + " bytes)");
  // A message longer than what is left of the file is a cut-off tail: nothing is allocated for
  // the sizes it claims.
  if (offset_ + sizeof head + topic_size + payload_size > size_) return cut();
  out.topic.resize(topic_size);
  out.payload.resize(payload_size);
  if (!in_.read(out.topic.data(), topic_size)) return cut();
  if (!in_.read(reinterpret_cast<char*>(out.payload.data()), payload_size)) return cut();
  offset_ += sizeof head + topic_size + payload_size;
  return true;
}

bool is_recording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8];
  return in.read(head, sizeof head) && std::memcmp(head, magic, 8) == 0;
}

}  // namespace usolver
