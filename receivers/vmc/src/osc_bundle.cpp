#include "usolver/vmc/osc_bundle.hpp"

#include <cstring>

namespace usolver {

namespace {
void pad(std::vector<std::uint8_t>& b) {
  while (b.size() % 4) b.push_back(0);
}
void put_be32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(v >> s));
}
void put_string(std::vector<std::uint8_t>& b, std::string_view s) {
  b.insert(b.end(), s.begin(), s.end());
  b.push_back(0);
  pad(b);
}
}  // namespace

OscBundle::OscBundle() { clear(); }

void OscBundle::clear() {
  bytes_.clear();
  put_string(bytes_, "#bundle");
  put_be32(bytes_, 0), put_be32(bytes_, 1);  // time tag 1: immediately
  message_start_ = 0;
}

void OscBundle::close_message() {
  if (!message_start_) return;
  const auto size = static_cast<std::uint32_t>(bytes_.size() - message_start_ - 4);
  for (int k = 0; k < 4; ++k) bytes_[message_start_ + k] = static_cast<std::uint8_t>(size >> (24 - 8 * k));
  message_start_ = 0;
}

OscBundle& OscBundle::message(std::string_view address, std::string_view type_tags) {
  close_message();
  message_start_ = bytes_.size();
  put_be32(bytes_, 0);
  put_string(bytes_, address);
  std::vector<std::uint8_t> tags{','};
  tags.insert(tags.end(), type_tags.begin(), type_tags.end());
  put_string(bytes_, std::string_view(reinterpret_cast<const char*>(tags.data()), tags.size()));
  return *this;
}

OscBundle& OscBundle::add(std::string_view s) {
  put_string(bytes_, s);
  return *this;
}
OscBundle& OscBundle::add(std::int32_t i) {
  put_be32(bytes_, static_cast<std::uint32_t>(i));
  return *this;
}
OscBundle& OscBundle::add(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_be32(bytes_, u);
  return *this;
}

const std::vector<std::uint8_t>& OscBundle::bytes() {
  close_message();
  return bytes_;
}

}  // namespace usolver
