#include "usolver/replay/c3d_writer.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "usolver/core/errors.hpp"

namespace usolver {
namespace {

// Little-endian (Intel) byte building.
struct Bytes {
  std::vector<std::uint8_t> b;
  void u8(int v) { b.push_back(static_cast<std::uint8_t>(v)); }
  void i16(int v) {
    const auto u = static_cast<std::uint16_t>(v);
    u8(u & 0xff), u8(u >> 8);
  }
  void f32(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int k = 0; k < 4; ++k) u8(static_cast<int>((u >> (8 * k)) & 0xff));
  }
  void text(const std::string& s) { b.insert(b.end(), s.begin(), s.end()); }
};

class Parameters {
 public:
  void group(int id, const std::string& name) {
    begin(name, -id);
    link();
    out_.u8(0);  // no description
  }
  void i16(int group, const std::string& name, int value) {
    begin(name, group);
    link();
    out_.u8(2), out_.u8(0), out_.i16(value), out_.u8(0);
  }
  void f32(int group, const std::string& name, float value) {
    begin(name, group);
    link();
    out_.u8(4), out_.u8(0), out_.f32(value), out_.u8(0);
  }
  void strings(int group, const std::string& name, const std::vector<std::string>& values, std::size_t width) {
    begin(name, group);
    link();
    out_.u8(-1), out_.u8(2), out_.u8(static_cast<int>(width)), out_.u8(static_cast<int>(values.size()));
    for (const auto& v : values) out_.text(v + std::string(width - v.size(), ' '));
    out_.u8(0);
  }
  /// The finished section, padded to whole 512-byte blocks; the last record links to 0.
  std::vector<std::uint8_t> finish() {
    close_link(true);
    std::vector<std::uint8_t> section(4 + out_.b.size());
    section[0] = 1, section[1] = 0x50, section[3] = 84;  // first block, key, (block count), Intel
    std::copy(out_.b.begin(), out_.b.end(), section.begin() + 4);
    section.resize((section.size() + 511) / 512 * 512, 0);
    section[2] = static_cast<std::uint8_t>(section.size() / 512);
    return section;
  }

 private:
  void begin(const std::string& name, int id) {
    close_link(false);
    out_.u8(static_cast<int>(name.size())), out_.u8(id), out_.text(name);
  }
  void link() {
    link_at_ = out_.b.size();
    out_.i16(0);
  }
  // The offset field counts from itself to the next record.
  void close_link(bool last) {
    if (link_at_ == 0) return;
    const int offset = last ? 0 : static_cast<int>(out_.b.size() - link_at_);
    out_.b[link_at_] = static_cast<std::uint8_t>(offset & 0xff);
    out_.b[link_at_ + 1] = static_cast<std::uint8_t>((offset >> 8) & 0xff);
    link_at_ = 0;
  }
  Bytes out_;
  std::size_t link_at_ = 0;
};

}  // namespace

void write_c3d(const std::string& path, const C3dTake& take) {
  const int points = static_cast<int>(take.labels.size());
  if (points == 0 || points > 255) throw BadInputError(path + ": expected 1 to 255 points, got " + std::to_string(points));
  if (take.frame_count < 1 || take.first_frame < 1 || take.first_frame + take.frame_count - 1 > 65535)
    throw BadInputError(path + ": expected frames within 1..65535, got " + std::to_string(take.first_frame) + ".." +
                        std::to_string(take.first_frame + take.frame_count - 1));
  const std::size_t samples = static_cast<std::size_t>(take.frame_count) * points;
  if (take.positions_mm.size() != samples * 3 || take.valid.size() != samples)
    throw BadInputError(path + ": expected " + std::to_string(samples) + " samples, got a different count");
  std::size_t width = 4;
  for (const auto& l : take.labels) width = std::max(width, l.size());
  if (width > 32) throw BadInputError(path + ": expected labels of at most 32 characters");

  // The data start depends on the parameter section's size, which does not depend on its value.
  auto parameters = [&](int data_start) {
    Parameters p;
    p.group(1, "POINT");
    p.i16(1, "USED", points);
    p.i16(1, "FRAMES", static_cast<int>(take.frame_count));
    p.f32(1, "SCALE", -1.0f);
    p.f32(1, "RATE", static_cast<float>(take.rate_hz));
    p.i16(1, "DATA_START", data_start);
    p.strings(1, "UNITS", {"mm"}, 2);
    p.strings(1, "LABELS", take.labels, width);
    p.strings(1, "DESCRIPTIONS", std::vector<std::string>(take.labels.size()), 1);
    p.group(2, "ANALOG");
    p.i16(2, "USED", 0);
    p.f32(2, "RATE", static_cast<float>(take.rate_hz));
    return p.finish();
  };
  const int data_start = 2 + static_cast<int>(parameters(0).size() / 512);
  const auto section = parameters(data_start);

  Bytes header;
  header.u8(2), header.u8(0x50);
  header.i16(points);
  header.i16(0);  // analog measurements per frame
  header.i16(static_cast<int>(take.first_frame));
  header.i16(static_cast<int>(take.first_frame + take.frame_count - 1));
  header.i16(10);  // max interpolation gap
  header.f32(-1.0f);
  header.i16(data_start);
  header.i16(0);
  header.f32(static_cast<float>(take.rate_hz));
  header.b.resize(512, 0);

  std::ofstream out(path, std::ios::binary);
  if (!out) throw BadInputError(path + ": cannot write the file");
  out.write(reinterpret_cast<const char*>(header.b.data()), static_cast<std::streamsize>(header.b.size()));
  out.write(reinterpret_cast<const char*>(section.data()), static_cast<std::streamsize>(section.size()));
  Bytes data;
  for (std::size_t i = 0; i < samples; ++i) {
    const bool ok = take.valid[i] != 0;
    for (int k = 0; k < 3; ++k) data.f32(ok ? take.positions_mm[i * 3 + static_cast<std::size_t>(k)] : 0.f);
    data.f32(ok ? 0.f : -1.f);
  }
  data.b.resize((data.b.size() + 511) / 512 * 512, 0);
  out.write(reinterpret_cast<const char*>(data.b.data()), static_cast<std::streamsize>(data.b.size()));
  if (!out) throw BadInputError(path + ": write failed");
}

}  // namespace usolver
