#pragma once
// Whether this CPU runs the instruction set usolver was compiled for (cmake/instruction_set.cmake).
// These functions are built for the baseline x86-64 whatever the rest is built for, and use no
// inline library code, so they can run (and say why) where the rest cannot.

#include <cstddef>

namespace usolver {

/// The extensions this build needs and this CPU lacks, e.g. "AVX2 FMA BMI2 (x86-64-v3)"; "" when
/// it runs here.
const char* missing_cpu_features();

/// "<program> was built for instructions this CPU lacks: ... Rebuild it ..." into `out` (at most
/// `size` bytes), the one message of the tools' start-up check and of libusolver.so. Returns
/// snprintf's result.
int describe_missing_cpu_features(const char* program, char* out, std::size_t size);

/// Referenced by tool_main so that every tool links the start-up check: before any static
/// initialiser of the program runs, a CPU that cannot run the build gets a message and
/// exit_unsupported_cpu instead of an illegal-instruction crash somewhere later.
extern const bool cpu_checked_at_start;

}  // namespace usolver
