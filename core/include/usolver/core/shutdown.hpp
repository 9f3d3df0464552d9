#pragma once

namespace usolver {

/// Installs SIGINT and SIGTERM handlers that only set a flag; loops poll stop_requested().
void install_shutdown_handlers();
bool stop_requested() noexcept;
/// Lets a program end its loops the same way a signal would (e.g. at the end of a take).
void request_stop() noexcept;

}  // namespace usolver
