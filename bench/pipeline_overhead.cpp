// Per-frame cost of the path usolver-live runs, on the real demo capture, one frame at a time:
// decode + verify a MarkerFrame, hand it through libusolver.so's C ABI (PluginEngine: C form,
// copy, label mapping, queue), the solve thread (ring, solve), take the pose back through the
// C ABI, encode it and publish it over ZeroMQ (inproc, one subscriber draining). Run twice in one
// process: with the classical cluster solver (its solve is ~1 us, so the figure is the overhead)
// and with the default streaming model (what a stage sees, solve included).
// Usage: usolver-bench-pipeline [C3D] [frames]
#include <atomic>
#include "usolver/replay/demo_capture.hpp"
#include <cstdio>
#include <thread>
#include <zmq.hpp>

#include "usolver/plugin/plugin_engine.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/core/latency_summary.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/transport/subscriber.hpp"

namespace {
using namespace usolver;

// The capture's frames encoded as they would arrive on the wire.
std::vector<std::vector<std::uint8_t>> encode_take(const C3dTake& take) {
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
  return wire;
}

// Times `frames` frames (the take looped, frame numbers rising) through `engine`, in us each.
LatencySummary time_path(PluginEngine& engine, const std::vector<std::vector<std::uint8_t>>& wire, long frames, Publisher& pub) {
  Encoder enc;
  MarkerFrame decoded;
  PoseFrame pose;
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(frames));
  for (long n = 0; n < frames; ++n) {
    const auto& bytes = wire[static_cast<std::size_t>(n) % wire.size()];
    const auto t0 = monotonic_ns();
    if (decode({bytes.data(), bytes.size()}, decoded) != DecodeError::none) throw std::runtime_error("decode failed");
    decoded.frame_number = n;
    engine.push(decoded, wall_clock_ns());
    if (!engine.take_next(pose, std::chrono::milliseconds(1000))) continue;  // a solve failure: counted below
    pose.publish_time_ns = wall_clock_ns();
    pub.send("pose/bench", enc.encode(pose));
    us.push_back(static_cast<double>(monotonic_ns() - t0) / 1e3);
  }
  return summarize(std::move(us));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : demo_capture_path();
  const long frames = argc > 2 ? std::atol(argv[2]) : 20000;
  const auto wire = encode_take(read_c3d(path));
  zmq::context_t ctx(1);
  Publisher pub(ctx, "inproc://bench");
  Subscriber sub(ctx, "inproc://bench");
  std::atomic<bool> done{false};
  std::thread drain([&] {
    ReceivedMessage m;
    while (!done) sub.receive(m, std::chrono::milliseconds(10));
  });
  std::printf("per frame through the C ABI as usolver-live runs it (decode, push, solve thread, take, encode, "
              "publish), %ld frames of %s:\n", frames, path.c_str());
  for (const char* solver : {"cluster", "usolver"}) {
    PluginEngineOptions o;
    o.solver = solver;  // usolver: the default model, the shipped streaming one
    PluginEngine engine(o);
    const auto s = time_path(engine, wire, frames, pub);
    const auto c = engine.counters();
    std::printf("  %-8s (%s): p50 %.2f us   p99 %.2f us   p99.9 %.2f us   max %.2f us   (%zu poses, %llu solve failures)\n",
                solver, std::string(solver) == "cluster" ? "a ~1 us solve: the overhead" : "the default streaming model",
                s.p50, s.p99, s.p999, s.max, s.count, static_cast<unsigned long long>(c.solve_failures));
  }
  done = true;
  drain.join();
  return 0;
}
