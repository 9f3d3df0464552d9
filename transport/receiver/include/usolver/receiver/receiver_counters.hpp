#pragma once
#include <cstdint>

namespace usolver {

/// What a Receiver saw since it was made.
struct ReceiverCounters {
  std::uint64_t poses = 0;                   ///< poses accepted
  std::uint64_t stale = 0;                   ///< poses older than ReceiverOptions::max_pose_age on
                                             ///< arrival, not handed on
  std::uint64_t dropped = 0;                 ///< gaps in a subject's frame numbers
  std::uint64_t repeated = 0;                ///< a subject's frame number seen again
  std::uint64_t source_restarts = 0;         ///< frame numbers went back or jumped ahead past
                                             ///< ReceiverOptions::max_gap_frames (a new take, a replay loop)
  std::uint64_t implausible_times = 0;       ///< poses whose timestamps give no latency (a wrap, 0,
                                             ///< over a minute): counted, left out of the latencies
  std::uint64_t rejected = 0;                ///< buffers that were not a valid usolver message
  std::uint64_t skeleton_updates = 0;        ///< SkeletonDefinitions with a version new to a subject
  std::uint64_t skeleton_requests = 0;       ///< re-fetches asked for, a pose named an unknown version
  std::uint64_t poses_without_skeleton = 0;  ///< poses whose skeleton version was not (yet) known
  std::uint64_t publisher_restarts = 0;      ///< the publisher's start time changed
  std::uint64_t duplicate_publishers = 0;    ///< Status from a second publisher under one name (two
                                             ///< workers on one shard): never taken for a restart
  std::uint64_t reconnects = 0;              ///< sockets rebuilt after a silence
  std::uint64_t refused_handshakes = 0;      ///< CURVE handshakes that failed (a key not admitted, a
                                             ///< wrong server key); retried every second
};

}  // namespace usolver
