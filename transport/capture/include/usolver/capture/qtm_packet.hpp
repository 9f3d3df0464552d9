#pragma once
// Qualisys QTM RT protocol packets (little-endian, TCP port 22223): the framing, the 3D data
// components and the 3D parameters' label list. Wire facts: docs/capture-systems.md.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace usolver {

enum class QtmType : std::uint32_t { error = 0, command = 1, xml = 2, data = 3, no_more_data = 4, c3d_file = 5, event = 6,
                                     discover = 7, qtm_file = 8 };

struct QtmPacket {
  QtmType type = QtmType::error;
  std::vector<std::uint8_t> body;  ///< after the 8-byte header
  /// The body as text, without its trailing NUL (commands, errors, XML).
  std::string text() const;
};

/// Cuts a TCP byte stream into packets. A size below the header or above 16 MiB cannot be
/// resynchronised from: error() says so and the connection has to be closed.
class QtmStream {
 public:
  void feed(const std::uint8_t* data, std::size_t size);
  bool next(QtmPacket& out);
  const std::string& error() const noexcept { return error_; }

 private:
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;
  std::string error_;
};

/// A whole packet: header and body (text packets end with a NUL).
std::vector<std::uint8_t> encode_qtm(QtmType type, std::string_view text);
std::vector<std::uint8_t> encode_qtm(QtmType type, const std::vector<std::uint8_t>& body);

/// The 3D markers of one data packet, labeled, in the order of the 3D parameters' labels; positions
/// in mm in QTM's global frame, a missing marker NaN.
struct QtmFrame {
  std::uint64_t timestamp_us = 0;
  std::uint32_t frame = 0;
  bool has_3d = false;     ///< the packet had a 3D or 3D-with-residuals component
  bool residuals = false;  ///< ... with residuals (then `residual` has one per marker)
  std::uint16_t drop_rate_2d = 0, out_of_sync_rate_2d = 0;
  std::vector<std::array<float, 3>> markers;
  std::vector<float> residual;
};

/// Decodes a data packet's body; other components are skipped by their size. Returns why it
/// is malformed, "" when it is not.
std::string decode_qtm_frame(const std::uint8_t* body, std::size_t size, QtmFrame& out);
/// A data packet with one component: 3D, or 3D with residuals when `frame.residuals`.
std::vector<std::uint8_t> encode_qtm_frame(const QtmFrame& frame);

/// The labels of `<The_3D>` in GetParameters' XML, in order; `error` says what is missing.
std::vector<std::string> qtm_labels(std::string_view xml, std::string& error);
/// XML for GetParameters: General (the frequency) and 3D (Z up, the labels), as QTM lays it out.
std::string qtm_parameters_xml(const std::vector<std::string>& labels, double frequency_hz, bool general, bool three_d);

}  // namespace usolver
