#pragma once
#include <cstdint>

namespace usolver {

/// An engine's totals since it started; every pushed frame that does not become a pose is in one
/// of them.
struct EngineCounters {
  std::uint64_t frames_in = 0;        ///< frames pushed
  std::uint64_t poses_solved = 0;     ///< poses solved and queued for the host
  std::uint64_t poses_unread = 0;     ///< solved poses discarded because nobody took them in time
  std::uint64_t duplicates = 0;       ///< repeated or out-of-order frame numbers
  std::uint64_t dropped = 0;          ///< gaps in source frame numbers
  std::uint64_t skipped = 0;          ///< pushed but not solved (solving fell behind: latest wins)
  std::uint64_t solve_failures = 0;   ///< windows the solver could not solve (e.g. no root markers)
  std::uint64_t unknown_labels = 0;   ///< label occurrences not in the solver's marker slots
  std::uint64_t duplicate_labels = 0;
  std::uint64_t non_finite = 0;       ///< NaN / infinite coordinates, treated as occluded
  std::uint64_t rejected = 0;         ///< frames refused as malformed (e.g. a subject name too long)
  std::uint64_t source_restarts = 0;  ///< frame numbers jumped a window or more (ahead or back):
                                      ///< a new take, a replay loop, a corrupt or hostile number
  std::uint64_t subjects_refused = 0; ///< frames of subjects beyond the engine's max_subjects
};

}  // namespace usolver
