#pragma once
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace usolver {

/// One recorded wire message: the ZeroMQ topic and payload exactly as received.
struct RecordedMessage {
  std::uint64_t receive_time_ns = 0;  ///< host wall clock when the recorder received it
  std::string topic;
  std::vector<std::uint8_t> payload;
};

/// Appends messages to a recording file: an 8-byte magic "USOLVREC", a u32 format version,
/// then per message (little-endian) u64 receive_time_ns, u32 topic size, u32 payload size,
/// topic bytes, payload bytes. Flushed on close; a crash loses at most the buffered tail.
class RecordingWriter {
 public:
  explicit RecordingWriter(const std::string& path);  ///< throws BadInputError
  void write(const RecordedMessage& message);
  void flush();
  std::uint64_t count() const noexcept { return count_; }

 private:
  std::string path_;
  std::ofstream out_;
  std::uint64_t count_ = 0;
};

/// Reads a recording back in order. A cut-off last message (a recorder that was killed) ends
/// the recording with a warning; any other damage throws BadInputError naming the offset.
class RecordingReader {
 public:
  explicit RecordingReader(const std::string& path);
  /// False at the end of the recording.
  bool next(RecordedMessage& out);
  bool truncated_tail() const noexcept { return truncated_tail_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::uint64_t offset_ = 0;
  std::uint64_t size_ = 0;  ///< of the file, bytes
  bool truncated_tail_ = false;
};

/// True if the file starts with the recording magic (to tell recordings from C3D files).
bool is_recording(const std::string& path);

}  // namespace usolver
