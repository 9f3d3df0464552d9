// The start-up half of cpu_features.hpp, apart from missing_cpu_features so that libraries
// (libusolver.so) can ask without exiting their host. Built for the baseline x86-64.
#include <cstdio>
#include <cstdlib>

#include "usolver/core/cpu_features.hpp"
#include "usolver/core/exit_code.hpp"

namespace usolver {

namespace {
// Priority 101: before the program's ordinary static initialisers, whose code may already use the
// instructions in question.
__attribute__((constructor(101))) void exit_unless_this_cpu_runs_the_build() {
  if (missing_cpu_features()[0] == '\0') return;
  char message[320];
  describe_missing_cpu_features("usolver", message, sizeof message);
  std::fprintf(stderr, "%s\n", message);
  std::_Exit(exit_unsupported_cpu);
}
}  // namespace

const bool cpu_checked_at_start = true;

}  // namespace usolver
