#pragma once
#include <cstdint>

namespace usolver {

/// The one list of an engine's counters, X(name, usolver_counters field, meaning): the struct
/// below, the solve engine's atomics and the C ABI's usolver_counters are all built from it, by
/// name, never by position.
#define USOLVER_ENGINE_COUNTERS(X)                                                                         \
  X(frames_in, frames_in, "frames pushed")                                                               \
  X(poses_solved, poses_solved, "poses solved and queued for the host")                                  \
  X(poses_unread, poses_unread, "solved poses discarded because nobody took them in time")               \
  X(duplicates, duplicates, "repeated or out-of-order frame numbers")                                    \
  X(dropped, dropped, "gaps in source frame numbers (shorter than the window)")                          \
  X(skipped, skipped, "pushed but not solved (solving fell behind: latest wins)")                        \
  X(solve_failures, solve_failures, "windows the solver could not solve (e.g. no root markers)")         \
  X(unknown_labels, unknown_labels, "label occurrences not in the solver's marker slots")                \
  X(duplicate_labels, duplicate_labels, "labels seen twice in one frame")                                \
  X(non_finite, non_finite, "NaN / infinite coordinates, treated as occluded")                           \
  X(out_of_range, out_of_range, "markers farther from the origin than max_marker_distance, treated as missing") \
  X(rejected, rejected_frames, "frames refused as malformed (e.g. a subject name too long)")             \
  X(source_restarts, source_restarts, "frame numbers jumped a window or more, ahead or back: a new take, " \
                                      "a replay loop, a corrupt or hostile number")                      \
  X(subjects_refused, subjects_refused, "frames of subjects beyond the engine's max_subjects")            \
  X(subjects_dropped, subjects_dropped, "subjects silent for subject_timeout_s, dropped (slots given back)")

/// An engine's totals since it started; every pushed frame that does not become a pose is in one
/// of them.
struct EngineCounters {
#define USOLVER_COUNTER_FIELD(name, c_name, meaning) std::uint64_t name = 0;
  USOLVER_ENGINE_COUNTERS(USOLVER_COUNTER_FIELD)
#undef USOLVER_COUNTER_FIELD
};

}  // namespace usolver
