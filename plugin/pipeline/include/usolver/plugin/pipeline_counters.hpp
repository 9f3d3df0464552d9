#pragma once
#include <cstdint>

namespace usolver {

/// Totals since a pipeline started; every frame that does not become a pose is in one of them.
struct PipelineCounters {
  std::uint64_t frames_in = 0;     ///< marker frames decoded
  std::uint64_t frames_out = 0;    ///< poses published
  std::uint64_t rejected = 0;      ///< buffers that were not a valid MarkerFrame
  std::uint64_t duplicates = 0;    ///< repeated or out-of-order frame numbers
  std::uint64_t dropped = 0;       ///< gaps in source frame numbers
  std::uint64_t skipped = 0;       ///< received but not solved (solving fell behind)
  std::uint64_t solve_failures = 0;  ///< windows the solver could not solve (e.g. no root markers)
  std::uint64_t publish_failures = 0;
  std::uint64_t unknown_labels = 0;  ///< label occurrences not in the profile
  std::uint64_t duplicate_labels = 0;
  std::uint64_t non_finite = 0;      ///< NaN / infinite coordinates, treated as occluded
  std::uint64_t out_of_range = 0;    ///< markers beyond --max-marker-distance, treated as missing
  std::uint64_t source_restarts = 0; ///< a subject's frame numbers jumped a window or more
  std::uint64_t subjects_refused = 0;///< frames of subjects beyond the engine's subject limit
  std::uint64_t subjects_dropped = 0;///< subjects silent for the subject timeout, dropped (slots given back)
  std::uint64_t other_shards = 0;    ///< frames of subjects that other workers solve (not an error)
};

}  // namespace usolver
