// Per-frame cost of the pipeline around the solve, on the real demo capture: decode + verify a
// MarkerFrame, map 42 labels to 41 slots, push into the ring, encode the pose, publish it over
// ZeroMQ (inproc, one subscriber draining). Usage: usolver-bench-pipeline [C3D] [frames]
#include <atomic>
#include <cstdio>
#include <thread>
#include <zmq.hpp>

#include "usolver/plugin/marker_mapper.hpp"
#include "usolver/plugin/window_ring.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/solver/cluster_solver.hpp"
#include "usolver/transport/clock.hpp"
#include "usolver/transport/codec.hpp"
#include "usolver/transport/latency_summary.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/transport/subscriber.hpp"

int main(int argc, char** argv) {
  using namespace usolver;
  const std::string path = argc > 1 ? argv[1] : USOLVER_DEMO_CAPTURE;
  const long frames = argc > 2 ? std::atol(argv[2]) : 20000;
  const auto take = read_c3d(path);
  const auto profile = load_marker_profile(default_profile_path());
  auto solver = make_cluster_solver(profile);
  zmq::context_t ctx(1);
  Publisher pub(ctx, "inproc://bench");
  Subscriber sub(ctx, "inproc://bench");
  std::atomic<bool> done{false};
  std::thread drain([&] {
    ReceivedMessage m;
    while (!done) sub.receive(m, std::chrono::milliseconds(10));
  });
  // Pre-encode the capture's frames, as they would arrive on the wire.
  Encoder enc;
  std::vector<std::vector<std::uint8_t>> wire;
  MarkerFrame f;
  f.subject = "bench";
  f.names = take.labels;
  f.positions_mm.resize(take.labels.size());
  f.validity.resize(take.labels.size());
  for (std::int64_t i = 0; i < take.frame_count; ++i) {
    for (int p = 0; p < take.point_count; ++p) {
      const float* x = take.position(i, p);
      f.positions_mm[static_cast<std::size_t>(p)] = {x[0], x[1], x[2]};
      f.validity[static_cast<std::size_t>(p)] = take.is_valid(i, p) ? MarkerValidity::valid : MarkerValidity::occluded;
    }
    f.frame_number = i;
    const auto v = enc.encode(f);
    wire.emplace_back(v.data, v.data + v.size);
  }
  MarkerMapper mapper(profile.markers);
  WindowRing ring(64, static_cast<int>(profile.markers.size()));
  std::vector<float> positions(profile.markers.size() * 3);
  std::vector<std::uint8_t> observed(profile.markers.size());
  MarkerFrame decoded;
  PoseFrame pose;
  solver->solve(ring.window(), 63, pose);  // sizes the pose; the solve itself is not timed
  pose.joints.resize(profile.skeleton.joint_names.size());
  pose.confidence.resize(pose.joints.size());
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(frames));
  for (long n = 0; n < frames; ++n) {
    const auto& bytes = wire[static_cast<std::size_t>(n) % wire.size()];
    const auto t0 = monotonic_ns();
    if (decode({bytes.data(), bytes.size()}, decoded) != DecodeError::none) return 1;
    mapper.map(decoded, positions.data(), observed.data());
    ring.push({n, 0, 0, std::nullopt}, positions.data(), observed.data());
    pose.frame_number = n;
    pub.send("pose/bench", enc.encode(pose));
    us.push_back(static_cast<double>(monotonic_ns() - t0) / 1e3);
  }
  done = true;
  drain.join();
  const auto s = summarize(us);
  std::printf("pipeline overhead per frame (decode, map, ring, encode, publish; no solve), %zu frames of %s:\n"
              "  p50 %.2f us   p99 %.2f us   max %.2f us\n", s.count, path.c_str(), s.p50, s.p99, s.max);
  return 0;
}
