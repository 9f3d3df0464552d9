#pragma once
// The shared main() of every usolver-<verb>: --help / --version, logs on stderr, SIGINT /
// SIGTERM handlers, and one exit code per kind of failure (see exit_code.hpp).
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "usolver/core/cpu_features.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/core/exit_code.hpp"
#include "usolver/core/shutdown.hpp"

namespace usolver {

template <typename Body>
int tool_main(CLI::App& app, int argc, char** argv, Body body) {
  // A real read, so the linker pulls in the check that ran before main (a discarded (void) read
  // emits no reference, and the check silently went missing).
  if (!cpu_checked_at_start) return exit_runtime;
  app.set_version_flag("--version", app.get_name() + " " USOLVER_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_usage;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt(app.get_name()));
  spdlog::set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  install_shutdown_handlers();
  try {
    return body();
  } catch (const BadInputError& e) {
    spdlog::error("{}", e.what());
    return exit_bad_input;
  } catch (const BindError& e) {
    spdlog::error("{}", e.what());
    return exit_bind_failure;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return exit_runtime;
  }
}

}  // namespace usolver
