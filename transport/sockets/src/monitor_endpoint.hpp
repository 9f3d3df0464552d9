#pragma once
// Inside transport/sockets: where a socket monitor publishes its events.
#include <atomic>
#include <cstdint>
#include <string>

namespace usolver::detail {

/// "inproc://usolver-monitor-<what>-<n>", unique in this process (one per zmq_socket_monitor).
inline std::string monitor_endpoint(const char* what) {
  static std::atomic<std::uint64_t> next{0};
  return std::string("inproc://usolver-monitor-") + what + "-" + std::to_string(next++);
}

}  // namespace usolver::detail
