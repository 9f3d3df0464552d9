#include "usolver/replay/c3d_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>

#include "usolver/core/errors.hpp"
#include "usolver/core/printable.hpp"

namespace usolver {
namespace {

enum class Processor { intel = 84, dec = 85, mips = 86 };

// Reads numbers in the file's processor format, bounds-checked.
class Bytes {
 public:
  Bytes(const std::string& path, const std::vector<std::uint8_t>& data) : path_(path), d_(data) {}
  void set_processor(Processor p) { p_ = p; }
  std::size_t size() const { return d_.size(); }

  [[noreturn]] void fail(const std::string& what) const { throw BadInputError(path_ + ": " + what); }
  void need(std::size_t at, std::size_t n, const char* what) const {
    if (at > d_.size() || n > d_.size() - at)
      fail(std::string(what) + " at byte " + std::to_string(at) + " runs past the end of the file (" +
           std::to_string(d_.size()) + " bytes)");
  }
  std::uint8_t u8(std::size_t at) const { return d_[at]; }
  const char* chars(std::size_t at) const { return reinterpret_cast<const char*>(d_.data() + at); }
  std::int8_t i8(std::size_t at) const { return static_cast<std::int8_t>(d_[at]); }
  std::uint16_t u16(std::size_t at) const {
    const auto a = d_[at], b = d_[at + 1];
    return p_ == Processor::mips ? static_cast<std::uint16_t>(a << 8 | b) : static_cast<std::uint16_t>(b << 8 | a);
  }
  std::int16_t i16(std::size_t at) const { return static_cast<std::int16_t>(u16(at)); }
  float f32(std::size_t at) const {
    std::uint8_t b[4];
    std::memcpy(b, &d_[at], 4);
    std::uint32_t bits;
    if (p_ == Processor::mips) {
      bits = std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 | b[3];
    } else if (p_ == Processor::dec) {
      // VAX F-float: 16-bit words swapped relative to IEEE, exponent bias 128 vs 127 and an
      // implicit 0.1f mantissa: the IEEE reading is 4x the value.
      bits = std::uint32_t(b[1]) << 24 | std::uint32_t(b[0]) << 16 | std::uint32_t(b[3]) << 8 | b[2];
      float f;
      std::memcpy(&f, &bits, 4);
      return f * 0.25f;
    } else {
      bits = std::uint32_t(b[3]) << 24 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[1]) << 8 | b[0];
    }
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }

 private:
  const std::string& path_;
  const std::vector<std::uint8_t>& d_;
  Processor p_ = Processor::intel;
};

struct Parameter {
  int group_id = 0;
  std::int8_t type = 0;  // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  std::size_t data = 0;  // byte offset of the values
  std::size_t count() const {
    std::size_t n = 1;
    for (int d : dims) n *= static_cast<std::size_t>(d);
    return n;
  }
};

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return s.substr(i);
}

std::string upper_trimmed(std::string s) {
  s = trimmed(std::move(s));
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

class ParameterTable {
 public:
  ParameterTable(const Bytes& b, std::size_t start, std::size_t end, std::vector<std::string>& warnings)
      : b_(b) {
    std::map<int, std::string> groups;
    std::vector<std::pair<std::string, Parameter>> params;
    std::size_t pos = start + 4;
    while (pos + 2 <= end) {
      const int name_len = std::abs(static_cast<int>(b.i8(pos)));
      const int id = b.i8(pos + 1);
      if (name_len == 0 || id == 0) break;  // end of the parameter section
      b.need(pos + 2, static_cast<std::size_t>(name_len) + 2, "a parameter name");
      std::string name(b.chars(pos + 2), static_cast<std::size_t>(name_len));
      const std::size_t offset_at = pos + 2 + static_cast<std::size_t>(name_len);
      const int offset = b.i16(offset_at);
      if (id < 0) {
        groups[-id] = upper_trimmed(name);
      } else {
        Parameter p;
        p.group_id = id;
        std::size_t q = offset_at + 2;
        b.need(q, 2, "parameter header");
        p.type = b.i8(q);
        const int ndims = b.u8(q + 1);
        if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
          b.fail("parameter " + printable(name) + " has data type " + std::to_string(p.type) + " (expected -1, 1, 2 or 4)");
        b.need(q + 2, static_cast<std::size_t>(ndims), "parameter dimensions");
        for (int i = 0; i < ndims; ++i) p.dims.push_back(b.u8(q + 2 + static_cast<std::size_t>(i)));
        p.data = q + 2 + static_cast<std::size_t>(ndims);
        const auto bytes = p.count() * static_cast<std::size_t>(std::abs(p.type));
        if (p.data + bytes > end) {
          warnings.push_back("parameter " + printable(upper_trimmed(name)) + " lies outside the parameter section; ignored");
        } else {
          params.emplace_back(upper_trimmed(name), p);
        }
      }
      if (offset <= 0) break;  // the last parameter
      const std::size_t next = offset_at + static_cast<std::size_t>(offset);
      if (next <= pos || next + 2 > end) {
        warnings.push_back("parameter " + printable(upper_trimmed(name)) + " points to a next entry at byte " +
                           std::to_string(next) + ", outside the parameter section; stopped reading parameters there");
        break;
      }
      pos = next;
    }
    for (auto& [name, p] : params) {
      const auto g = groups.find(p.group_id);
      if (g != groups.end()) table_.emplace(g->second + ":" + name, p);
    }
  }

  const Parameter* find(const std::string& key) const {
    const auto it = table_.find(key);
    return it == table_.end() ? nullptr : &it->second;
  }
  std::optional<double> number(const std::string& key, std::size_t index = 0) const {
    const auto* p = find(key);
    if (!p || p->type == -1 || index >= p->count()) return std::nullopt;
    const auto at = p->data + index * static_cast<std::size_t>(p->type);
    switch (p->type) {
      case 1: return static_cast<double>(b_.u8(at));
      case 2: return static_cast<double>(b_.i16(at));
      default: return static_cast<double>(b_.f32(at));
    }
  }
  // An int16 the writer meant as unsigned (counts beyond 32767).
  std::optional<double> count(const std::string& key) const {
    const auto* p = find(key);
    if (p && p->type == 2 && p->count() >= 1) return static_cast<double>(b_.u16(p->data));
    return number(key);
  }
  std::vector<std::string> strings(const std::string& key) const {
    std::vector<std::string> out;
    const auto* p = find(key);
    if (!p || p->type != -1) return out;
    if (p->dims.empty()) return {std::string(1, static_cast<char>(b_.u8(p->data)))};
    const auto len = static_cast<std::size_t>(p->dims[0]);
    const auto n = p->dims.size() >= 2 ? p->count() / std::max<std::size_t>(len, 1) : 1;
    for (std::size_t i = 0; i < n; ++i)
      out.push_back(trimmed(std::string(b_.chars(p->data + i * len), len)));
    return out;
  }

 private:
  const Bytes& b_;
  std::map<std::string, Parameter> table_;
};

}  // namespace

C3dTake read_c3d(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInputError(path + ": cannot open file");
  std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Bytes b(path, data);
  if (data.size() < 512)
    b.fail("file is " + std::to_string(data.size()) + " bytes; a C3D file has at least a 512-byte header");
  if (data[1] != 0x50) b.fail("not a C3D file: header byte 2 is " + std::to_string(data[1]) + ", expected 80 (0x50)");
  const std::size_t param_start = (static_cast<std::size_t>(std::max<int>(data[0], 1)) - 1) * 512;
  b.need(param_start, 4, "the parameter section");
  const int proc = data[param_start + 3];
  if (proc < 84 || proc > 86)
    b.fail("unknown processor type " + std::to_string(proc) + " (expected 84 Intel, 85 DEC or 86 MIPS)");
  b.set_processor(static_cast<Processor>(proc));

  C3dTake take;
  take.path = path;
  take.processor = proc == 84 ? "Intel" : proc == 85 ? "DEC" : "MIPS";
  // The section ends where its block count says, or at the data when that lies further: some
  // writers (SGI samples) understate the count.
  const std::size_t header_data_block = b.u16(16);
  const std::size_t param_blocks = std::max<std::size_t>(data[param_start + 2], 1);
  std::size_t param_end = param_start + param_blocks * 512;
  if (header_data_block > 0) param_end = std::max(param_end, (header_data_block - 1) * 512);
  param_end = std::min(data.size(), param_end);
  ParameterTable params(b, param_start, param_end, take.warnings);

  const int header_points = b.u16(2);
  const int analog_per_frame = b.u16(4);
  const std::int64_t header_first = b.u16(6), header_last = b.u16(8);
  const float header_scale = b.f32(12);
  const float header_rate = b.f32(20);

  take.point_count = static_cast<int>(params.count("POINT:USED").value_or(header_points));
  const double scale = params.number("POINT:SCALE").value_or(header_scale);
  take.float_storage = scale < 0;
  take.rate_hz = params.number("POINT:RATE").value_or(header_rate);
  if (!(take.rate_hz > 0) || !std::isfinite(take.rate_hz))
    b.fail("expected a positive POINT:RATE, got " + std::to_string(take.rate_hz));
  std::size_t data_block = static_cast<std::size_t>(params.count("POINT:DATA_START").value_or(0));
  if (data_block == 0) data_block = header_data_block;  // some writers leave the parameter at 0
  if (data_block == 0) b.fail("data section starts at block 0 in both the header and POINT:DATA_START");

  // Frame range: 16-bit in the header; longer takes put it in TRIAL:ACTUAL_*_FIELD or POINT:FRAMES.
  take.first_frame = header_first;
  std::int64_t frames = header_last - header_first + 1;
  auto field = [&](const char* key) -> std::optional<std::int64_t> {
    const auto* p = params.find(key);
    if (!p || p->type != 2 || p->count() < 2) return std::nullopt;
    return std::int64_t(b.u16(p->data)) | std::int64_t(b.u16(p->data + 2)) << 16;
  };
  if (auto s = field("TRIAL:ACTUAL_START_FIELD"), e = field("TRIAL:ACTUAL_END_FIELD"); s && e && *e >= *s) {
    take.first_frame = *s;
    frames = *e - *s + 1;
  } else if (auto f = params.count("POINT:FRAMES"); header_last == 65535 && f && *f > frames) {
    frames = static_cast<std::int64_t>(*f);
  }
  if (frames < 0) b.fail("header says last frame " + std::to_string(header_last) + " before first frame " + std::to_string(header_first));

  const std::size_t word = take.float_storage ? 4 : 2;
  const std::size_t frame_bytes = (static_cast<std::size_t>(take.point_count) * 4 + analog_per_frame) * word;
  const std::size_t data_start = (data_block - 1) * 512;
  if (data_start > data.size()) b.fail("data section starts at byte " + std::to_string(data_start) + ", past the end of the file");
  const std::size_t available = frame_bytes ? (data.size() - data_start) / frame_bytes : 0;
  if (take.point_count > 0 && static_cast<std::size_t>(frames) > available)
    b.fail("truncated: the header promises " + std::to_string(frames) + " frames, the file holds " +
           std::to_string(available));
  take.frame_count = take.point_count > 0 ? frames : 0;

  take.labels = params.strings("POINT:LABELS");
  for (int k = 2; static_cast<int>(take.labels.size()) < take.point_count; ++k) {
    const auto more = params.strings("POINT:LABELS" + std::to_string(k));
    if (more.empty()) break;
    take.labels.insert(take.labels.end(), more.begin(), more.end());
  }
  if (static_cast<int>(take.labels.size()) < take.point_count)
    take.warnings.push_back("only " + std::to_string(take.labels.size()) + " labels for " +
                            std::to_string(take.point_count) + " points; the rest are named *<index>");
  take.labels.resize(static_cast<std::size_t>(std::max(take.point_count, 0)));
  for (std::size_t i = 0; i < take.labels.size(); ++i)
    if (take.labels[i].empty()) take.labels[i] = "*" + std::to_string(i);

  const auto units = params.strings("POINT:UNITS");
  take.units = units.empty() ? "mm" : units[0];
  const std::string u = upper_trimmed(take.units);
  // Writers spell units freely and fixed-width fields cut them short ("mete" for metres).
  auto starts = [&](const char* prefix) { return u.rfind(prefix, 0) == 0; };
  double to_mm = 1;
  if (u.empty() || starts("MM") || starts("MILLI")) to_mm = 1;
  else if (starts("CM") || starts("CENTI")) to_mm = 10;
  else if (u == "M" || starts("METE") || starts("METR")) to_mm = 1000;
  else b.fail("expected POINT:UNITS mm, cm or m, got '" + printable(take.units) + "'");

  const auto n = static_cast<std::size_t>(take.frame_count) * static_cast<std::size_t>(take.point_count);
  take.positions_mm.resize(n * 3);
  take.valid.resize(n);
  const double coordinate_scale = (take.float_storage ? 1.0 : std::abs(scale)) * to_mm;
  for (std::int64_t f = 0; f < take.frame_count; ++f) {
    std::size_t at = data_start + static_cast<std::size_t>(f) * frame_bytes;
    for (int p = 0; p < take.point_count; ++p, at += 4 * word) {
      const auto i = static_cast<std::size_t>(f) * static_cast<std::size_t>(take.point_count) + static_cast<std::size_t>(p);
      float xyz[3];
      double residual;
      if (take.float_storage) {
        for (int c = 0; c < 3; ++c) xyz[c] = b.f32(at + 4 * static_cast<std::size_t>(c));
        residual = b.f32(at + 12);
      } else {
        for (int c = 0; c < 3; ++c) xyz[c] = static_cast<float>(b.i16(at + 2 * static_cast<std::size_t>(c)));
        residual = b.i16(at + 6);
      }
      const bool ok = residual >= 0 && std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2]);
      take.valid[i] = ok;
      for (int c = 0; c < 3; ++c)
        take.positions_mm[i * 3 + static_cast<std::size_t>(c)] = ok ? static_cast<float>(xyz[c] * coordinate_scale) : 0.f;
    }
  }
  return take;
}

}  // namespace usolver
