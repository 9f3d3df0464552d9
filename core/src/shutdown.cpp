#include "usolver/core/shutdown.hpp"

#include <atomic>
#include <csignal>

namespace usolver {
namespace {
std::atomic<bool> stop_flag{false};
extern "C" void on_signal(int) { stop_flag.store(true); }
}  // namespace

void install_shutdown_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() noexcept { return stop_flag.load(std::memory_order_relaxed); }
void request_stop() noexcept { stop_flag.store(true); }

}  // namespace usolver
