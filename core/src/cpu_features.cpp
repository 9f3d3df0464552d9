#include "usolver/core/cpu_features.hpp"

#include <cstdio>

namespace usolver {

const char* missing_cpu_features() {
#if defined(USOLVER_NEEDS_X86_64_V3)
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma") || !__builtin_cpu_supports("bmi2"))
    return "AVX2 FMA BMI2 (x86-64-v3)";
#endif
  return "";
}

int describe_missing_cpu_features(const char* program, char* out, std::size_t size) {
  return std::snprintf(out, size,
                       "%s was built for instructions this CPU lacks: %s. Rebuild it on this machine, or with "
                       "cmake -DUSOLVER_ARCH=x86-64 for any x86-64 CPU (README, Quick start).",
                       program, missing_cpu_features());
}

}  // namespace usolver
