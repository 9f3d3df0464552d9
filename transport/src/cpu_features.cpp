#include "usolver/transport/cpu_features.hpp"

namespace usolver {

const char* missing_cpu_features() {
#if defined(USOLVER_NEEDS_X86_64_V3)
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma") || !__builtin_cpu_supports("bmi2"))
    return "AVX2 FMA BMI2 (x86-64-v3)";
#endif
  return "";
}

}  // namespace usolver
