#pragma once

namespace usolver {

/// Process exit codes shared by every usolver-<verb> executable.
enum ExitCode : int {
  exit_ok = 0,            ///< success, including a stop by SIGINT / SIGTERM
  exit_usage = 2,         ///< bad command line
  exit_bad_input = 3,     ///< an input file (capture, recording, profile, model) is unusable
  exit_bind_failure = 4,  ///< an endpoint could not be bound or connected
  exit_runtime = 5,       ///< anything else that went wrong while running
  exit_unsupported_cpu = 6,  ///< built for instructions this CPU lacks (cpu_features.hpp)
};

}  // namespace usolver
