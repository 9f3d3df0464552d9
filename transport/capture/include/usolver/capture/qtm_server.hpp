#pragma once
// A QTM RT server (protocol 1.x, little-endian): what usolver-replay --serve qtm runs, so QTM
// receivers (the npm package qualisys-rt, usolver-live's qtm://) work without QTM.
#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "usolver/wire/marker_frame.hpp"

namespace usolver {

struct QtmServerOptions {
  std::string bind = "127.0.0.1";  ///< loopback unless told otherwise
  std::uint16_t port = 22223;
};

/// Answers Version, QTMVersion, ByteOrder, GetState, GetParameters (General, 3D, All),
/// GetCurrentFrame and StreamFrames (AllFrames, Frequency:N, FrequencyDivisor:N; components 3D and
/// 3DRes over TCP) and Stop; other commands get an error packet saying so. Up to 16 clients.
class QtmServer {
 public:
  explicit QtmServer(QtmServerOptions options);  ///< listens; throws BindError
  ~QtmServer();
  QtmServer(const QtmServer&) = delete;
  QtmServer& operator=(const QtmServer&) = delete;

  /// The 3D labels ("Subject:Marker"), in the order frames carry markers, and the capture rate.
  void set_labels(std::vector<std::string> labels, double frequency_hz);
  /// Accepts clients and answers their commands, waiting up to `wait`.
  void serve(std::chrono::milliseconds wait);
  /// One frame to each streaming client: positions in mm, NaN for a missing marker.
  void send_frame(std::uint32_t frame, std::uint64_t timestamp_us, const std::vector<std::array<float, 3>>& markers_mm);
  /// One capture frame from every subject's MarkerFrame of it (p_WM in mm), their markers one
  /// after another in the order set_labels was given; a marker that is not valid is sent as NaN.
  void send_frame(const std::vector<MarkerFrame>& subjects, std::uint64_t timestamp_us);
  /// The take is over: "no more data" to each streaming client.
  void end_of_data();

  std::size_t clients() const noexcept;
  std::size_t streaming_clients() const noexcept;
  std::uint16_t port() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
