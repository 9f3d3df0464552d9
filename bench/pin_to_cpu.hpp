#pragma once
// Pins the calling thread to one CPU for a measurement; cpu < 0 leaves it free.
#include <sched.h>

#include <cstdio>

inline bool pin_to_cpu(int cpu, const char* tool) {
  if (cpu < 0) return true;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set) == 0) return true;
  std::fprintf(stderr, "%s: cannot pin to cpu %d\n", tool, cpu);
  return false;
}
