#pragma once
// Bounds-checked little-endian reading and writing for the capture protocols' decoders and
// encoders. A read past the end sets a flag and yields zeros: decoders check ok() once per section
// instead of at every field, and never read outside the buffer.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace usolver::capture_detail {

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <typename T>
  T read() {
    T v{};
    if (!take(sizeof(T))) return v;
    std::memcpy(&v, data_ + pos_ - sizeof(T), sizeof(T));  // the host is little-endian (x86-64, arm64)
    return v;
  }
  /// A NUL-terminated string; a string with no NUL before the end is a failure.
  std::string cstring() {
    if (failed_) return {};
    const void* nul = std::memchr(data_ + pos_, 0, size_ - pos_);
    if (!nul) return fail(), std::string();
    const auto n = static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - (data_ + pos_));
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n + 1;
    return s;
  }
  /// A fixed-size field holding a NUL-terminated string (NatNet's char[256] names).
  std::string fixed_string(std::size_t n) {
    if (!take(n)) return {};
    const char* p = reinterpret_cast<const char*>(data_ + pos_ - n);
    return std::string(p, strnlen(p, n));
  }
  bool skip(std::size_t n) { return take(n); }
  /// A count that must fit in what is left, `min_item_bytes` each: a corrupt count fails here
  /// instead of reserving gigabytes.
  std::uint32_t count(std::size_t min_item_bytes) {
    const auto n = read<std::int32_t>();
    if (failed_) return 0;
    if (n < 0 || static_cast<std::uint64_t>(n) * min_item_bytes > size_ - pos_) return fail(), 0;
    return static_cast<std::uint32_t>(n);
  }

  bool ok() const noexcept { return !failed_; }
  std::size_t position() const noexcept { return pos_; }
  std::size_t remaining() const noexcept { return size_ - pos_; }
  void fail() noexcept { failed_ = true; }

 private:
  bool take(std::size_t n) {
    if (failed_ || n > size_ - pos_) return fail(), false;
    pos_ += n;
    return true;
  }
  const std::uint8_t* data_;
  std::size_t size_, pos_ = 0;
  bool failed_ = false;
};

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  template <typename T>
  void write(T v) {
    const auto at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  void cstring(std::string_view s) {
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }
  void fixed_string(std::string_view s, std::size_t n) {
    const auto at = out_.size();
    out_.resize(at + n, 0);
    std::memcpy(out_.data() + at, s.data(), std::min(s.size(), n - 1));
  }
  void bytes(const std::uint8_t* p, std::size_t n) { out_.insert(out_.end(), p, p + n); }
  /// Writes a placeholder int32 and returns its offset, for a size or count patched later.
  std::size_t placeholder() {
    write<std::int32_t>(0);
    return out_.size() - 4;
  }
  void patch(std::size_t at, std::int32_t v) { std::memcpy(out_.data() + at, &v, 4); }
  std::size_t size() const noexcept { return out_.size(); }

 private:
  std::vector<std::uint8_t>& out_;
};

}  // namespace usolver::capture_detail
