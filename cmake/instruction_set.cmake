# The instruction set every target is compiled for. x86-64-v3 (AVX2, FMA, BMI2: Intel since
# Haswell, 2013; AMD since Excavator, 2015) widens Eigen's kernels from 4 to 8 floats: the
# streaming model's frame takes 0.54x the time of the baseline x86-64 build (docs/network.md).
# "auto" picks it when the machine that builds can run it, so a build always runs where it was
# made; a tool moved to an older CPU says so and exits (tools/src/cpu_check_at_start.cpp).
set(USOLVER_ARCH "auto" CACHE STRING
    "-march for every target: auto (x86-64-v3 when this machine runs it, else the compiler's default), or a value such as x86-64, x86-64-v3, native")
set(USOLVER_MARCH "")
if(USOLVER_ARCH STREQUAL "auto")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
    check_cxx_source_runs([[
      int main() {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2") ? 0 : 1;
      }]] USOLVER_HOST_RUNS_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
    if(USOLVER_HOST_RUNS_X86_64_V3)
      set(USOLVER_MARCH x86-64-v3)
    endif()
  endif()
elseif(USOLVER_ARCH)
  set(USOLVER_MARCH ${USOLVER_ARCH})
endif()
if(NOT USOLVER_MARCH)
  set(USOLVER_MARCH "the compiler's default")
else()
  add_compile_options(-march=${USOLVER_MARCH})
  if(USOLVER_MARCH STREQUAL "x86-64-v3")
    add_compile_definitions(USOLVER_NEEDS_X86_64_V3)
  endif()
endif()
message(STATUS "usolver: instruction set ${USOLVER_MARCH} (USOLVER_ARCH=${USOLVER_ARCH})")
