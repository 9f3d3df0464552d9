#include "usolver/core/subject_shard.hpp"

#include <cstdint>

namespace usolver {

int subject_shard(std::string_view subject, int shards) noexcept {
  if (shards < 2) return 0;
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : subject) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return static_cast<int>(h % static_cast<std::uint64_t>(shards));
}

}  // namespace usolver
