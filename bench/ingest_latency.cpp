// What a capture system's own protocol costs usolver-live's ingest, against the ZeroMQ source:
// the demo capture's frames sent at a stage's rate over loopback, timed from the send to the
// MarkerFrame the ingest thread hands the engine (decoded, names resolved, mm in usolver's frame).
//   ZeroMQ:  Publisher -> Subscriber -> decode (what usolver-live runs for tcp://)
//   NatNet:  NatNetServer -> NatNetClient (UDP, NatNet 4.1; natnet://)
//   QTM RT:  QtmServer -> QtmClient (TCP, 3D with residuals; qtm://)
// Prints p50 / p99 / max per source and each capture protocol's p99 over ZeroMQ's, from one run.
// Usage: usolver-bench-ingest [frames=2400] [rate_hz=240]
#include <atomic>
#include <cstdio>
#include <functional>
#include <thread>
#include <zmq.hpp>

#include "usolver/capture/capture_source.hpp"
#include "usolver/capture/natnet_server.hpp"
#include "usolver/capture/qtm_server.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/core/latency_summary.hpp"
#include "usolver/replay/c3d_marker_frame.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/replay/demo_capture.hpp"
#include "usolver/replay/pacer.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/transport/subscriber.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/wire/message_kind.hpp"

namespace {
using namespace usolver;
using namespace std::chrono_literals;

struct Timing {
  std::vector<std::uint64_t> sent_ns, ready_ns;  // wall clock, per frame index
};

// Sends `frames` frames at `rate_hz` with `send(frame, index)`, `serve` between them; the receiver
// thread runs `receive` until every frame is in or 2 s after the last was sent.
LatencySummary run(const std::vector<MarkerFrame>& take, int frames, double rate_hz, const std::function<void(const MarkerFrame&, int)>& send,
                   const std::function<void()>& serve, const std::function<void(Timing&, std::atomic<bool>&)>& receive) {
  Timing t;
  t.sent_ns.assign(static_cast<std::size_t>(frames), 0);
  t.ready_ns.assign(static_cast<std::size_t>(frames), 0);
  std::atomic<bool> stop{false};
  std::thread receiver([&] { receive(t, stop); });
  const auto settle = monotonic_ns() + 1'000'000'000;  // connect, model definitions, subscriptions
  while (monotonic_ns() < settle) serve(), std::this_thread::sleep_for(5ms);
  Pacer pacer(1.0);
  pacer.restart();
  for (int i = 0; i < frames; ++i) {
    pacer.wait_until(static_cast<std::uint64_t>(i * 1e9 / rate_hz));
    MarkerFrame f = take[static_cast<std::size_t>(i) % take.size()];
    f.frame_number = i + 1;
    t.sent_ns[static_cast<std::size_t>(i)] = wall_clock_ns();
    send(f, i);
    serve();
  }
  const auto end = monotonic_ns() + 2'000'000'000;
  while (monotonic_ns() < end && t.ready_ns.back() == 0) serve(), std::this_thread::sleep_for(1ms);
  stop = true;
  receiver.join();
  std::vector<double> us;
  int lost = 0;
  for (int i = 0; i < frames; ++i) {
    if (t.ready_ns[static_cast<std::size_t>(i)] == 0) {
      ++lost;
      continue;
    }
    us.push_back(static_cast<double>(t.ready_ns[static_cast<std::size_t>(i)] - t.sent_ns[static_cast<std::size_t>(i)]) / 1e3);
  }
  if (lost) std::printf("  (%d of %d frames never arrived)\n", lost, frames);
  return summarize(std::move(us));
}

void mark(Timing& t, const MarkerFrame& f) {
  const auto i = static_cast<std::size_t>(f.frame_number - 1);
  if (i < t.ready_ns.size() && t.ready_ns[i] == 0) t.ready_ns[i] = wall_clock_ns();
}

void print(const char* name, const LatencySummary& s) {
  std::printf("%-8s p50 %7.1f us   p99 %7.1f us   max %8.1f us   (%zu frames)\n", name, s.p50, s.p99, s.max, s.count);
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 2400;
  const double rate_hz = argc > 2 ? std::atof(argv[2]) : 240.0;
  const auto c3d = read_c3d(demo_capture_path());
  std::vector<MarkerFrame> take(static_cast<std::size_t>(c3d.frame_count));
  for (std::size_t i = 0; i < take.size(); ++i) {
    fill_marker_frame(c3d, static_cast<std::int64_t>(i), take[i]);
    take[i].subject = "bench";
  }
  std::printf("usolver-bench-ingest: %d frames of the demo capture (%zu markers) at %g Hz over loopback\n", frames,
              take[0].names.size(), rate_hz);

  zmq::context_t context(1);
  Publisher pub(context, "tcp://127.0.0.1:0");
  Encoder encoder;
  const auto zmq_s = run(take, frames, rate_hz,
      [&](const MarkerFrame& f, int) { pub.send(topic(MessageKind::marker_frame, f.subject), encoder.encode(f)); }, [] {},
      [&](Timing& t, std::atomic<bool>& stop) {
        Subscriber sub(context, pub.endpoint(), {topic_prefix(MessageKind::marker_frame)});
        ReceivedMessage msg;
        MarkerFrame f;
        while (!stop) {
          if (!sub.receive(msg, 20ms)) continue;
          if (decode(msg.bytes(), f) == DecodeError::none) mark(t, f);
        }
      });
  print("ZeroMQ", zmq_s);

  NatNetServer natnet({"127.0.0.1", 0});
  std::vector<std::string> names;
  for (const auto& n : take[0].names) names.push_back(n);
  natnet.set_subjects({{"bench", names}});
  // What usolver-live's ingest thread runs for a capture URL.
  auto read_source = [](const std::string& url) {
    return [url](Timing& t, std::atomic<bool>& stop) {
      const auto source = open_capture_source(url);
      std::vector<MarkerFrame> out;
      while (!stop) {
        out.clear();
        source->poll(out, 20ms);
        for (const auto& f : out) mark(t, f);
      }
    };
  };
  const std::string natnet_url = "natnet://127.0.0.1:" + std::to_string(natnet.port()) + "?data_port=0";
  const auto natnet_s = run(take, frames, rate_hz, [&](const MarkerFrame& f, int) { natnet.send_frame({f}, 0.0); },
      [&] { natnet.serve(0ms); }, read_source(natnet_url));
  print("NatNet", natnet_s);

  QtmServer qtm({"127.0.0.1", 0});
  std::vector<std::string> labels;
  for (const auto& n : names) labels.push_back("bench:" + n);
  qtm.set_labels(labels, rate_hz);
  const std::string qtm_url = "qtm://127.0.0.1:" + std::to_string(qtm.port());
  const auto qtm_s = run(take, frames, rate_hz, [&](const MarkerFrame& f, int) { qtm.send_frame({f}, 0); },
      [&] { qtm.serve(0ms); }, read_source(qtm_url));
  print("QTM RT", qtm_s);
  std::printf("over ZeroMQ at p99: NatNet %+.1f us, QTM RT %+.1f us (target: at most +200 us)\n", natnet_s.p99 - zmq_s.p99,
              qtm_s.p99 - zmq_s.p99);
  return 0;
}
