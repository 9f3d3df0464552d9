#pragma once
// A QTM RT client inside usolver-live: qtm://HOST[:PORT] (port 22223, little-endian).
#include <memory>
#include <string>

#include "usolver/capture/capture_source.hpp"

namespace usolver {

struct QtmClientOptions {
  std::string host;
  std::uint16_t port = 22223;
  std::string subject = "qtm";  ///< the subject of labels without a "Subject:" prefix
};
QtmClientOptions parse_qtm_url(const std::string& url, const CaptureOptions& options = {});

/// Connects (again a second after the connection is lost), sets protocol version 1.24, reads the
/// labels and frequency (GetParameters General 3D) and streams every frame's 3D markers with
/// residuals (StreamFrames AllFrames 3DRes; plain 3D when the server does not offer residuals).
/// Labels are grouped by their prefix ("Actor:LFHD" is subject Actor's LFHD).
class QtmClient final : public CaptureSource {
 public:
  QtmClient(const std::string& url, QtmClientOptions options);
  ~QtmClient() override;
  void poll(std::vector<MarkerFrame>& out, std::chrono::milliseconds timeout) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
