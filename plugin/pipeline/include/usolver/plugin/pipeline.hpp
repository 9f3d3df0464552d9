#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "usolver/capture/capture_source.hpp"
#include "usolver/capture/label_map.hpp"
#include "usolver/plugin/pipeline_counters.hpp"
#include "usolver/plugin/engine.hpp"
#include "usolver/core/latency_summary.hpp"
#include "usolver/transport/socket_security.hpp"

namespace usolver {

struct PipelineOptions {
  /// Connects a SUB here for MarkerFrames; or a capture system's own protocol, natnet://HOST or
  /// qtm://HOST (usolver/capture/capture_source.hpp), read in the ingest thread with no extra hop.
  std::string in_endpoint = "tcp://127.0.0.1:5550";
  CaptureOptions capture;
  /// --labels: every frame's subject and markers renamed before the engine sees them.
  std::optional<LabelMap> labels;
  std::string out_endpoint = "tcp://127.0.0.1:5551";  ///< binds an XPUB here for poses
  /// A worker of several: connect the XPUB to a proxy's XSUB (usolver-proxy) instead of binding.
  bool out_connect = false;
  /// This worker solves the subjects with subject_shard(name, shards) == shard; frames of the
  /// others are left to their workers (counted in PipelineCounters::other_shards).
  int shard = 0, shards = 1;
  /// The Status topic's name ("status/<name>"); each worker behind one proxy needs its own.
  std::string status_name = "live";
  /// CURVE: none (loopback), or curve_server for both sockets with the clients admitted by the
  /// *.key files of curve_clients_dir (capture sources and receivers alike). With out_connect the
  /// output stays plain: the proxy guards the receivers' side.
  SocketSecurity security;
  std::string curve_clients_dir;
  std::uint64_t skeleton_period_ns = 1'000'000'000;  ///< SkeletonDefinition resend period
  std::uint64_t status_period_ns = 1'000'000'000;    ///< Status period
  /// A subject with no pose for this long is no longer greeted with its skeleton nor in Status
  /// (the engine drops it after its own subject timeout); 0 = never.
  std::uint64_t subject_timeout_ns = 5'000'000'000;
};

/// The live pipeline around an engine: ingest thread (SUB or capture client; verify, decode, push) -> engine (its
/// solve thread) -> publish thread (XPUB). Each thread owns its socket. Nothing on the hot path
/// throws; bad buffers are counted and logged, rate-limited.
class Pipeline {
 public:
  Pipeline(std::unique_ptr<Engine> engine, PipelineOptions options);
  ~Pipeline();  ///< stops and joins if still running
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Binds the output and connects the input, then starts the threads; throws BindError.
  void start();
  /// Drains what was received, publishes it, closes the sockets, joins the threads.
  void stop();
  /// True once a thread hit an unexpected error and the pipeline stopped itself, or the engine
  /// can no longer solve (Engine::failed).
  bool failed() const noexcept;

  PipelineCounters counters() const noexcept;
  /// Receive -> publish latency over the whole run, microseconds.
  LatencySummary latency_us() const;
  const EngineInfo& info() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usolver
