#pragma once
// The readers under fuzz take a path, as the tools do: each input is written to one file in
// /dev/shm (memory), named per process, and read back from there.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace usolver::fuzz {

inline std::string input_file(const std::uint8_t* data, std::size_t size, const char* suffix) {
  static const std::string path = "/dev/shm/usolver-fuzz-" + std::to_string(getpid()) + suffix;
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace usolver::fuzz
