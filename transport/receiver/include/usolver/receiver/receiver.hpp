#pragma once
// A small client over the wire contract, for engines receiving solved skeletons.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "usolver/receiver/receiver_counters.hpp"
#include "usolver/wire/pose_frame.hpp"
#include "usolver/wire/skeleton_definition.hpp"
#include "usolver/wire/status_report.hpp"

// libusolver_receiver.so exports this class alone.
#define USOLVER_RECEIVER_API __attribute__((visibility("default")))

namespace usolver {

struct ReceiverOptions {
  std::string endpoint = "tcp://127.0.0.1:5551";  ///< where usolver-live publishes (connects)
  std::string subject;                             ///< only this subject; empty = every subject
  /// Rebuild the socket when nothing arrived for this long after data had been flowing.
  std::chrono::milliseconds reconnect_after{2000};
  /// A pose received longer than this after it was published is stale: counted, not handed on
  /// (0 = no limit, for hosts whose clocks disagree by more).
  std::chrono::milliseconds max_pose_age{1000};
  /// A subject's frame numbers jumping further ahead than this are a source restart, not a gap.
  std::uint64_t max_gap_frames = 4096;
  /// Latency samples kept per kind: at least this many of the newest, at most twice as many
  /// (262,144: 18 minutes at 240 Hz; 8 MB for the four kinds at most).
  std::size_t latency_samples = 262'144;
  /// CURVE, where usolver-live (or usolver-proxy) runs with --curve-key: the server's public key
  /// and this receiver's key pair, Z85 text of 40 characters each (usolver-keygen writes them).
  /// All empty: no security (loopback).
  std::string curve_server_key{}, curve_public_key{}, curve_secret_key{};
};

/// What one poll() handled. `none` (nothing arrived) is an expected non-event.
enum class ReceiverEvent { none, pose, skeleton, status, rejected, publisher_restarted };

/// Subscribes to poses, skeletons and status; keeps each subject's current skeleton and latest
/// pose. A pose naming a skeleton version it does not hold makes it ask the publisher for the
/// definitions again; a publisher restart (a publisher's Status.started_ns changes) or a silence is recovered
/// from by itself. Move-only; owned by one thread (it owns its ZeroMQ socket).
class USOLVER_RECEIVER_API Receiver {
 public:
  explicit Receiver(ReceiverOptions options);
  ~Receiver();
  Receiver(Receiver&&) noexcept;
  Receiver& operator=(Receiver&&) noexcept;

  /// Waits up to `timeout` for one message and handles it. Never throws on bad data.
  ReceiverEvent poll(std::chrono::milliseconds timeout);

  /// The subject of the message poll() last handled.
  const std::string& last_subject() const noexcept;
  /// Every subject seen so far, sorted, without allocating; poll() may add one, so iterate
  /// between polls.
  const std::vector<std::string>& subjects() const noexcept;
  /// nullptr until the subject's first pose.
  const PoseFrame* latest_pose(const std::string& subject) const;
  /// The definition the subject's poses index into; nullptr until it arrived.
  const SkeletonDefinition* skeleton(const std::string& subject) const;
  /// The latest Status; nullptr until one arrived.
  const StatusReport* status() const;
  /// The latest Status of each publisher by name (its topic's "status/<name>": "live", or
  /// "live-0", "live-1", ... for sharded workers behind usolver-proxy).
  const std::map<std::string, StatusReport>& statuses() const noexcept;
  /// The Status name two publishers were last seen under ("" = never; counters().duplicate_publishers).
  const std::string& duplicate_publisher() const noexcept;

  const ReceiverCounters& counters() const noexcept;
  /// Per accepted pose, the newest ReceiverOptions::latency_samples or more, oldest first:
  /// publish - receive at usolver-live, and arrival here - capture, in ms.
  const std::vector<double>& pipeline_latency_ms() const noexcept;
  const std::vector<double>& end_to_end_latency_ms() const noexcept;
  /// The pipeline latency in two parts, where the pose carries its solve start (0: it does not):
  /// receive -> solve start (queued for the solve thread) and solve start -> publish, in ms.
  const std::vector<double>& waiting_latency_ms() const noexcept;
  const std::vector<double>& solving_latency_ms() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
