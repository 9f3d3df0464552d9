#pragma once
// Open Sound Control 1.0 bundles, as VMC sends them: messages of strings, int32 and float32
// arguments (big-endian, 4-byte aligned) in one "#bundle" with an "immediately" time tag.
#include <cstdint>
#include <string_view>
#include <vector>

namespace usolver {

class OscBundle {
 public:
  OscBundle();
  /// Starts a message at `address`; its arguments follow with add().
  OscBundle& message(std::string_view address, std::string_view type_tags);
  OscBundle& add(std::string_view s);
  OscBundle& add(std::int32_t i);
  OscBundle& add(float f);
  /// The bundle's bytes (the last message closed).
  const std::vector<std::uint8_t>& bytes();
  void clear();

 private:
  void close_message();
  std::vector<std::uint8_t> bytes_;
  std::size_t message_start_ = 0;  // where the open message's size field is; 0 = none open
};

}  // namespace usolver
