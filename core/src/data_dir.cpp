#include "usolver/core/data_dir.hpp"

#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace usolver {
namespace {

// The absolute path of the executable or shared library this function was linked into.
std::string this_binary() {
  Dl_info info{};
  // A bare name is the main program as it was invoked (found on PATH): /proc/self/exe knows better.
  if (dladdr(reinterpret_cast<void*>(&this_binary), &info) && info.dli_fname && std::strchr(info.dli_fname, '/')) {
    char resolved[PATH_MAX];
    if (realpath(info.dli_fname, resolved)) return resolved;
  }
  char exe[PATH_MAX];  // the main program, whose name dladdr may give bare
  const auto n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  return n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : std::string();
}

std::string parent(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::string binary_dir() {
  static const std::string dir = parent(this_binary());
  return dir;
}

std::string data_dir() {
  if (const char* env = std::getenv("USOLVER_DATA_DIR"); env && *env) return env;
  return parent(binary_dir()) + "/share/usolver";  // <prefix>/{bin,lib}/x -> <prefix>/share/usolver
}

std::string data_path(const std::string& relative) { return data_dir() + "/" + relative; }

std::string shared_data_dir() {
  if (const char* env = std::getenv("USOLVER_SHARED_DIR"); env && *env) return std::string(env) + "/data";
  std::string at = binary_dir(), fallback;
  for (int up = 0; up < 4 && at != "/" && at != "."; ++up) {
    at = parent(at);
    const std::string candidate = (at == "/" ? "" : at) + "/shared/data";
    if (access(candidate.c_str(), F_OK) == 0) return candidate;
    if (up == 2) fallback = candidate;  // <repo>/build/bin -> <repo>/../shared/data
  }
  return fallback.empty() ? "../shared/data" : fallback;
}

}  // namespace usolver
