#pragma once
#include <string_view>

namespace usolver {

/// Which of `shards` workers solves `subject`: FNV-1a (64-bit) of the name, modulo `shards`.
/// Stable across processes, machines and builds, so every worker and tool agrees without talking.
/// Returns 0 when `shards` < 2.
int subject_shard(std::string_view subject, int shards) noexcept;

}  // namespace usolver
