#pragma once
// When a long-running tool stops by itself: the flags every one of them shares, with one wording.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace usolver {

/// --duration S: stop after S seconds (0: until Ctrl-C).
inline CLI::Option* add_duration_flag(CLI::App& app, double& duration_s) {
  return app.add_option("--duration", duration_s, "stop after this many seconds (0 = until Ctrl-C)");
}

/// A receiving tool's --count N and --idle S, counting `what` arrives ("poses", "messages").
inline void add_count_and_idle_flags(CLI::App& app, std::uint64_t& count, double& idle_s, const std::string& what) {
  app.add_option("--count", count, "stop after this many " + what + " (0 = no limit)");
  app.add_option("--idle", idle_s, "stop once no " + what + " arrived for this many seconds after a first");
}

}  // namespace usolver
