#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace usolver {

/// Health of a live pipeline, published about once per second (see status.fbs).
/// One subject's actor calibration as a Status carries it.
struct CalibrationReport {
  std::string subject;
  std::string state;                  ///< none, collecting, calibrated, frozen, given or rejected
  std::uint32_t updates = 0;          ///< actors calibrated from the stream so far
  float rms_mm = 0.f;                 ///< marker residual of the newest one
  std::uint64_t skeleton_version = 0; ///< of the SkeletonDefinition its poses index into
  std::string reason;                 ///< why its last calibration was refused; "" = it was not
};

struct StatusReport {
  std::uint64_t time_ns = 0;
  std::string solver;
  std::string model;
  float rate_in_hz = 0.f, rate_out_hz = 0.f;
  std::uint64_t frames_in = 0, frames_out = 0;
  std::uint64_t dropped = 0, skipped = 0, rejected = 0, duplicates = 0;
  float latency_p50_us = 0.f, latency_p99_us = 0.f;
  std::uint64_t started_ns = 0;  ///< when the publisher started (ns since Unix epoch): a restart changes it
  std::uint64_t source_restarts = 0;  ///< a subject's frame numbers jumped a window or more
  std::uint64_t refused = 0;          ///< frames past a limit (subjects beyond the engine's maximum)
  std::vector<CalibrationReport> calibrations;  ///< per subject published so far
  std::uint64_t subjects_dropped = 0;  ///< subjects silent for the subject timeout, dropped (slots given back)
  std::string source;                  ///< a natnet:// or qtm:// URL, or the ZeroMQ endpoint
  std::string source_state;            ///< connecting, streaming or silent (a capture system's); "" for ZeroMQ
  std::uint64_t source_silent_ms = 0;  ///< since the capture system last sent anything
  std::uint64_t source_packets = 0, source_malformed = 0;
};

}  // namespace usolver
