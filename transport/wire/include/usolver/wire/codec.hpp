#pragma once
// Encoding and verified decoding of the wire messages. Decoding never throws: a bad buffer is a
// DecodeError value, so the hot path can count it and go on.
#include <memory>
#include <string_view>

#include "usolver/wire/byte_view.hpp"
#include "usolver/wire/marker_frame.hpp"
#include "usolver/wire/pose_frame.hpp"
#include "usolver/wire/skeleton_definition.hpp"
#include "usolver/wire/status_report.hpp"

namespace usolver {

/// Most markers one frame may carry; more is treated as a malformed message.
inline constexpr std::size_t max_markers_per_frame = 1024;

enum class DecodeError {
  none,
  wrong_identifier,     ///< not the expected message kind (or not ours at all)
  verification_failed,  ///< flatbuffers Verifier rejected it: truncated or corrupt
  missing_field,        ///< a required field is absent
  length_mismatch,      ///< names, positions and validity (or joints, confidence) disagree
  too_many_markers,
  newer_schema,         ///< schema_version newer than this build understands
  bad_hierarchy,        ///< a SkeletonDefinition parent that does not precede its joint
};

std::string_view to_string(DecodeError error) noexcept;

/// Reuses one flatbuffers builder; the returned view is valid until the next encode.
class Encoder {
 public:
  Encoder();
  ~Encoder();
  Encoder(Encoder&&) noexcept;
  Encoder& operator=(Encoder&&) noexcept;

  ByteView encode(const MarkerFrame& frame);
  ByteView encode(const SkeletonDefinition& definition);
  ByteView encode(const PoseFrame& pose);
  ByteView encode(const StatusReport& status);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Verify then decode into `out`, reusing its storage. On error `out` is unspecified.
DecodeError decode(ByteView bytes, MarkerFrame& out);
DecodeError decode(ByteView bytes, SkeletonDefinition& out);
DecodeError decode(ByteView bytes, PoseFrame& out);
DecodeError decode(ByteView bytes, StatusReport& out);

}  // namespace usolver
