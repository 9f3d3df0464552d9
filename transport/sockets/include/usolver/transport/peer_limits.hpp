#pragma once
// What one peer may make a usolver socket hold before anyone knows who it is (ZMQ_MAXMSGSIZE):
// ZeroMQ reads a frame's declared size first and disconnects a peer that declares more, before
// allocating, during the CURVE handshake as after it.
#include <cstdint>

namespace usolver {

/// Largest inbound message of a socket that carries MarkerFrames, poses, skeletons or Status:
/// the largest legitimate one (a MarkerFrame of 1,024 markers with 256-byte labels, ~0.3 MiB;
/// test_peer_limits measures it) with a margin.
inline constexpr std::int64_t max_data_message_bytes = std::int64_t{1} << 20;  // 1 MiB

/// Largest inbound message of a publishing (XPUB) socket: a subscription, one byte and a topic prefix.
inline constexpr std::int64_t max_subscription_bytes = 4096;

/// TCP connections one listening socket holds at once (ConnectionGuard); a stage's receivers and
/// sources are a few dozen.
inline constexpr int max_connections_per_socket = 256;

/// A peer that has not finished its ZMTP / CURVE handshake this long after connecting is
/// disconnected (ZMQ_HANDSHAKE_IVL; ZeroMQ's default is 30 s).
inline constexpr int handshake_timeout_ms = 3000;

}  // namespace usolver
