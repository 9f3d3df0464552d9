#include "usolver/capture/qtm_packet.hpp"

#include <cmath>
#include <cstring>

#include "byte_reader.hpp"
#include "usolver/core/markup_escape.hpp"

namespace usolver {

using capture_detail::ByteReader;
using capture_detail::ByteWriter;

namespace {
constexpr std::size_t header_bytes = 8;
constexpr std::uint32_t max_packet_bytes = 16u << 20;
constexpr std::uint32_t component_3d = 1, component_3d_residuals = 9;

std::string xml_unescape(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    static const std::pair<std::string_view, char> entities[] = {{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    bool matched = false;
    for (const auto& [e, c] : entities)
      if (s.substr(i, e.size()) == e) {
        out += c;
        i += e.size() - 1;
        matched = true;
        break;
      }
    if (!matched) out += '&';
  }
  return out;
}
}  // namespace

std::string QtmPacket::text() const {
  std::string s(body.begin(), body.end());
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

void QtmStream::feed(const std::uint8_t* data, std::size_t size) {
  if (start_ > 0 && start_ == buffer_.size()) buffer_.clear(), start_ = 0;
  buffer_.insert(buffer_.end(), data, data + size);
}

bool QtmStream::next(QtmPacket& out) {
  if (!error_.empty() || buffer_.size() - start_ < header_bytes) return false;
  ByteReader r(buffer_.data() + start_, buffer_.size() - start_);
  const auto size = r.read<std::uint32_t>();
  const auto type = r.read<std::uint32_t>();
  if (size < header_bytes || size > max_packet_bytes) {
    error_ = "a packet says it is " + std::to_string(size) + " bytes (at least 8, at most 16 MiB)";
    return false;
  }
  if (buffer_.size() - start_ < size) return false;
  out.type = static_cast<QtmType>(type);
  out.body.assign(buffer_.begin() + static_cast<std::ptrdiff_t>(start_ + header_bytes),
                  buffer_.begin() + static_cast<std::ptrdiff_t>(start_ + size));
  start_ += size;
  if (start_ > (1u << 20)) {  // keep the buffer from growing with the stream
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  return true;
}

std::vector<std::uint8_t> encode_qtm(QtmType type, const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  w.write(static_cast<std::uint32_t>(header_bytes + body.size()));
  w.write(static_cast<std::uint32_t>(type));
  w.bytes(body.data(), body.size());
  return out;
}

std::vector<std::uint8_t> encode_qtm(QtmType type, std::string_view text) {
  std::vector<std::uint8_t> body(text.begin(), text.end());
  body.push_back(0);
  return encode_qtm(type, body);
}

std::string decode_qtm_frame(const std::uint8_t* body, std::size_t size, QtmFrame& out) {
  ByteReader r(body, size);
  out.timestamp_us = r.read<std::uint64_t>();
  out.frame = r.read<std::uint32_t>();
  const auto components = r.read<std::uint32_t>();
  if (!r.ok()) return "the data packet's header is cut off";
  out.has_3d = false;
  for (std::uint32_t c = 0; c < components; ++c) {
    const auto at = r.position();
    const auto csize = r.read<std::uint32_t>();
    const auto ctype = r.read<std::uint32_t>();
    if (!r.ok() || csize < 8 || csize - 8 > r.remaining())
      return "component " + std::to_string(c + 1) + " of " + std::to_string(components) + " does not fit the packet";
    if (ctype == component_3d || ctype == component_3d_residuals) {
      const bool res = ctype == component_3d_residuals;
      ByteReader cr(body + at + 8, csize - 8);
      const auto n = cr.read<std::uint32_t>();
      out.drop_rate_2d = cr.read<std::uint16_t>();
      out.out_of_sync_rate_2d = cr.read<std::uint16_t>();
      const std::size_t per = res ? 16 : 12;
      if (!cr.ok() || static_cast<std::uint64_t>(n) * per != cr.remaining())
        return "a 3D component of " + std::to_string(csize) + " bytes cannot hold the " + std::to_string(n) + " markers it says";
      out.has_3d = true;
      out.residuals = res;
      out.markers.resize(n);
      out.residual.assign(res ? n : 0, 0.f);
      for (std::uint32_t i = 0; i < n; ++i) {
        for (auto& v : out.markers[i]) v = cr.read<float>();
        if (res) out.residual[i] = cr.read<float>();
      }
    }
    r.skip(csize - 8);
  }
  if (r.remaining() != 0) return std::to_string(r.remaining()) + " bytes left over after the components";
  return {};
}

std::vector<std::uint8_t> encode_qtm_frame(const QtmFrame& f) {
  std::vector<std::uint8_t> body;
  ByteWriter w(body);
  w.write(f.timestamp_us);
  w.write(f.frame);
  w.write<std::uint32_t>(1);
  const std::size_t per = f.residuals ? 16 : 12;
  w.write(static_cast<std::uint32_t>(8 + 8 + per * f.markers.size()));
  w.write(f.residuals ? component_3d_residuals : component_3d);
  w.write(static_cast<std::uint32_t>(f.markers.size()));
  w.write(f.drop_rate_2d);
  w.write(f.out_of_sync_rate_2d);
  for (std::size_t i = 0; i < f.markers.size(); ++i) {
    for (const float v : f.markers[i]) w.write(v);
    if (f.residuals) w.write(i < f.residual.size() ? f.residual[i] : 0.f);
  }
  return encode_qtm(QtmType::data, body);
}

std::vector<std::string> qtm_labels(std::string_view xml, std::string& error) {
  error.clear();
  std::vector<std::string> labels;
  const auto start = xml.find("<The_3D>");
  const auto end = xml.find("</The_3D>");
  if (start == std::string_view::npos || end == std::string_view::npos || end < start) {
    error = "the parameters have no <The_3D> section";
    return labels;
  }
  const auto section = xml.substr(start, end - start);
  for (std::size_t at = 0;;) {
    const auto label = section.find("<Label>", at);
    if (label == std::string_view::npos) break;
    const auto label_end = section.find("</Label>", label);
    const auto name = section.find("<Name>", label);
    const auto name_end = section.find("</Name>", label);
    if (label_end == std::string_view::npos || name == std::string_view::npos || name_end == std::string_view::npos ||
        name_end > label_end) {
      error = "label " + std::to_string(labels.size() + 1) + " has no <Name>";
      return {};
    }
    labels.push_back(xml_unescape(section.substr(name + 6, name_end - name - 6)));
    at = label_end;
  }
  return labels;
}

std::string qtm_parameters_xml(const std::vector<std::string>& labels, double frequency_hz, bool general, bool three_d) {
  std::string x = "<QTM_Parameters_Ver_1.19>";
  if (general)
    x += "<General><Frequency>" + std::to_string(static_cast<long>(std::lround(frequency_hz))) +
         "</Frequency><Capture_Time>0</Capture_Time><Start_On_External_Trigger>False</Start_On_External_Trigger>"
         "</General>";
  if (three_d) {
    x += "<The_3D><AxisUpwards>+Z</AxisUpwards><CalibrationTime></CalibrationTime><Labels>" + std::to_string(labels.size()) +
         "</Labels>";
    for (const auto& l : labels) x += "<Label><Name>" + escape_markup(l) + "</Name><RGBColor>16711680</RGBColor></Label>";
    x += "</The_3D>";
  }
  return x + "</QTM_Parameters_Ver_1.19>";
}

}  // namespace usolver
