#include "usolver/transport/bind_endpoint.hpp"

#include <thread>
#include <zmq.hpp>

#include "usolver/core/errors.hpp"

namespace usolver {

void bind_endpoint(zmq::socket_t& socket, const std::string& endpoint, std::chrono::milliseconds retry_for) {
  if (retry_for.count() > 0 && endpoint.rfind("ipc://", 0) == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto deadline = std::chrono::steady_clock::now() + retry_for;
  for (;;) {
    try {
      socket.bind(endpoint);
      return;
    } catch (const zmq::error_t& e) {
      if (std::chrono::steady_clock::now() >= deadline) throw BindError("cannot bind " + endpoint + ": " + e.what());
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
}

}  // namespace usolver
