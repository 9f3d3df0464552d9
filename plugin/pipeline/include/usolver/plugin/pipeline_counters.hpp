#pragma once
#include <cstdint>

namespace usolver {

/// The engine's counters (USOLVER_ENGINE_COUNTERS, engine_counters.hpp, where each is explained)
/// that a pipeline reports as the engine counts them, by name.
#define USOLVER_PIPELINE_ENGINE_COUNTERS(X) \
  X(frames_in) X(duplicates) X(dropped) X(solve_failures) X(unknown_labels) X(duplicate_labels) X(non_finite) X(out_of_range) \
  X(source_restarts) X(subjects_refused) X(subjects_dropped)

/// Totals since a pipeline started; every frame that does not become a pose is in one of them.
struct PipelineCounters {
#define USOLVER_PIPELINE_COUNTER_FIELD(name) std::uint64_t name = 0;
  USOLVER_PIPELINE_ENGINE_COUNTERS(USOLVER_PIPELINE_COUNTER_FIELD)
#undef USOLVER_PIPELINE_COUNTER_FIELD
  // What the pipeline itself adds:
  std::uint64_t frames_out = 0;        ///< poses published
  std::uint64_t rejected = 0;          ///< buffers that were not a valid MarkerFrame, the engine's and the capture source's malformed included
  std::uint64_t skipped = 0;           ///< received but not solved (solving fell behind), or solved and never published
  std::uint64_t publish_failures = 0;
  std::uint64_t other_shards = 0;      ///< frames of subjects that other workers solve (not an error)
};

}  // namespace usolver
