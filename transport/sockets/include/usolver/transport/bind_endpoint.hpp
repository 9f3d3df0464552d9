#pragma once
// Binding a listening socket, with the error every tool reports for it.
#include <chrono>
#include <string>

namespace zmq {
class socket_t;
}

namespace usolver {

/// Binds `socket` to `endpoint`; throws BindError "cannot bind ENDPOINT: why". With `retry_for`,
/// an endpoint whose old listener was just closed (ZeroMQ releases it on its I/O thread a moment
/// later) is tried again every 20 ms for that long; an ipc:// one waits 100 ms first, so that the
/// old listener's removal of its file comes before the new one makes it.
void bind_endpoint(zmq::socket_t& socket, const std::string& endpoint, std::chrono::milliseconds retry_for = {});

}  // namespace usolver
