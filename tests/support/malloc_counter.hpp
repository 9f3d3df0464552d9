#pragma once
// Counts heap allocations made through malloc (Eigen's and operator new's) by interposing it, for
// the "a frame allocates nothing" tests. Include it in one file of a test executable only: it
// defines malloc for the whole program.
#include <atomic>
#include <cstddef>

extern "C" void* __libc_malloc(std::size_t);
inline std::atomic<long> g_mallocs{0};
extern "C" void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
