// usolver-replay: publishes a C3D take or a recording as a capture system would.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <thread>
#include <zmq.hpp>

#include "usolver/capture/natnet_server.hpp"
#include "usolver/capture/qtm_server.hpp"
#include "usolver/core/marker_label.hpp"
#include "usolver/replay/c3d_marker_frame.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/replay/pacer.hpp"
#include "usolver/replay/recording.hpp"
#include "usolver/core/clock.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/wire/message_kind.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/tools/curve_flags.hpp"
#include "usolver/tools/tool_main.hpp"

namespace {
using namespace usolver;

struct Options {
  std::string file, endpoint = "tcp://127.0.0.1:5550", subject;
  std::string serve, bind = "127.0.0.1";  // --serve natnet|qtm: a capture system's server instead of ZeroMQ
  int port = 0;                           // its port (0 = the protocol's: NatNet 1510, QTM 22223)
  double speed = 1.0, wait_s = 5.0;
  bool loop = false;
  int subjects = 1;  // copies of the take sent as subjects NAME-1..NAME-N (a load test's actors)
  std::int64_t start = std::numeric_limits<std::int64_t>::min(), end = std::numeric_limits<std::int64_t>::max();
};

void wait_for_subscriber(Publisher& pub, double wait_s) {
  if (wait_s <= 0) return;
  const auto deadline = monotonic_ns() + static_cast<std::uint64_t>(wait_s * 1e9);
  while (!stop_requested() && monotonic_ns() < deadline) {
    if (pub.take_new_subscriptions() > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // let the peer's others arrive
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!stop_requested()) spdlog::warn("no subscriber after {:.1f} s; publishing anyway", wait_s);
}

// The prefix all labeled markers share ("Male:" -> "Male"), else the file's stem.
std::string default_subject(const C3dTake& take) {
  std::string prefix;
  for (const auto& l : take.labels) {
    const auto colon = l.rfind(':');
    if (colon == std::string::npos) continue;
    if (prefix.empty()) prefix = l.substr(0, colon);
    else if (prefix != l.substr(0, colon)) return std::filesystem::path(take.path).stem().string();
  }
  return prefix.empty() ? std::filesystem::path(take.path).stem().string() : prefix;
}

// Where the replayed frames go: MarkerFrames over ZeroMQ, or a NatNet or QTM server's stream. A
// capture frame is every subject's MarkerFrame of one frame number.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Waits up to `wait_s` for a first receiver.
  virtual void wait_for_receiver(double wait_s) = 0;
  /// The subjects and their markers (the names of their first frame), before the first frame.
  virtual void set_subjects(const std::vector<MarkerFrame>& first, double rate_hz) = 0;
  /// Messages sent for one capture frame.
  virtual std::uint64_t send(const std::vector<MarkerFrame>& frame, std::uint64_t offset_ns) = 0;
  /// Waits up to `ms` while nothing is due; a server answers its receivers meanwhile.
  virtual void idle(std::chrono::milliseconds ms) { std::this_thread::sleep_for(ms); }
  virtual void finish() {}
};

class ZmqSink final : public FrameSink {
 public:
  explicit ZmqSink(Publisher& pub) : pub_(pub) {}
  void wait_for_receiver(double wait_s) override { wait_for_subscriber(pub_, wait_s); }
  void set_subjects(const std::vector<MarkerFrame>&, double) override {}
  std::uint64_t send(const std::vector<MarkerFrame>& frame, std::uint64_t) override {
    std::uint64_t sent = 0;
    for (const auto& f : frame) sent += pub_.send(topic(MessageKind::marker_frame, f.subject), encoder_.encode(f));
    return sent;
  }

 private:
  Publisher& pub_;
  Encoder encoder_;
};

// Names as the capture systems send them: a marker set's own names (NatNet), "Subject:Marker" (QTM).
std::vector<std::string> bare_names(const MarkerFrame& f) {
  std::vector<std::string> out;
  for (const auto& n : f.names) out.emplace_back(strip_subject_prefix(n));
  return out;
}

// Serves until `ready` (a receiver that can take every frame) or `wait_s` passed.
template <typename Server, typename Ready>
void wait_for_client(Server& server, double wait_s, const char* what, Ready ready) {
  const auto deadline = monotonic_ns() + static_cast<std::uint64_t>(wait_s * 1e9);
  while (!stop_requested() && !ready() && monotonic_ns() < deadline) server.serve(std::chrono::milliseconds(20));
  if (!ready() && !stop_requested() && wait_s > 0) spdlog::warn("no {} client after {:.1f} s; serving anyway", what, wait_s);
}

class NatNetSink final : public FrameSink {
 public:
  explicit NatNetSink(NatNetServerOptions o) : bind_(o.bind), server_(std::move(o)) {
    spdlog::info("serving NatNet on udp://{}:{} (the command port; frames go unicast to each client)", bind_, server_.port());
  }
  void wait_for_receiver(double wait_s) override {
    wait_for_client(server_, wait_s, "NatNet", [&] { return server_.ready_clients() > 0; });
  }
  void set_subjects(const std::vector<MarkerFrame>& first, double) override {
    std::vector<std::pair<std::string, std::vector<std::string>>> subjects;
    for (const auto& f : first) subjects.emplace_back(f.subject, bare_names(f));
    server_.set_subjects(subjects);
  }
  std::uint64_t send(const std::vector<MarkerFrame>& frame, std::uint64_t offset_ns) override {
    server_.serve(std::chrono::milliseconds(0));
    server_.send_frame(frame, static_cast<double>(offset_ns) / 1e9);
    return server_.clients() > 0;
  }
  void idle(std::chrono::milliseconds ms) override { server_.serve(ms); }

 private:
  std::string bind_;
  NatNetServer server_;
};

class QtmSink final : public FrameSink {
 public:
  explicit QtmSink(QtmServerOptions o) : server_(o) {
    spdlog::info("serving QTM RT on tcp://{}:{}", o.bind, server_.port());
  }
  void wait_for_receiver(double wait_s) override {
    wait_for_client(server_, wait_s, "QTM", [&] { return server_.streaming_clients() > 0; });
  }
  void set_subjects(const std::vector<MarkerFrame>& first, double rate_hz) override {
    std::vector<std::string> labels;
    for (const auto& f : first)
      for (const auto& n : bare_names(f)) labels.push_back(f.subject + ":" + n);
    server_.set_labels(labels, rate_hz);
  }
  std::uint64_t send(const std::vector<MarkerFrame>& frame, std::uint64_t offset_ns) override {
    server_.serve(std::chrono::milliseconds(0));
    server_.send_frame(frame, offset_ns / 1000);
    return server_.streaming_clients() > 0;
  }
  void idle(std::chrono::milliseconds ms) override { server_.serve(ms); }
  void finish() override {
    server_.end_of_data();
    for (int k = 0; k < 10; ++k) server_.serve(std::chrono::milliseconds(20));  // let the last packets leave
  }

 private:
  QtmServer server_;
};

// Paces like Pacer::wait_until, answering receivers while it waits.
void wait_serving(Pacer& pacer, FrameSink& sink, std::uint64_t offset_ns, std::uint64_t start_ns, double speed) {
  if (speed > 0) {
    const auto due = start_ns + static_cast<std::uint64_t>(static_cast<double>(offset_ns) / speed);
    while (monotonic_ns() + 3'000'000 < due && !stop_requested())
      sink.idle(std::chrono::milliseconds((due - monotonic_ns()) / 1'000'000 - 2));
  }
  pacer.wait_until(offset_ns);
}

std::uint64_t replay_c3d(const Options& o, const C3dTake& take, FrameSink& sink) {
  for (const auto& w : take.warnings) spdlog::warn("{}: {}", o.file, w);
  if (take.frame_count == 0) throw BadInputError(o.file + ": no point frames to replay");
  const std::int64_t first = std::max(o.start, take.first_frame);
  const std::int64_t last = std::min(o.end, take.first_frame + take.frame_count - 1);
  if (first > last)
    throw BadInputError(o.file + ": --start/--end select no frames (the take has frames " +
                        std::to_string(take.first_frame) + " to " +
                        std::to_string(take.first_frame + take.frame_count - 1) + ")");
  MarkerFrame frame;
  const std::string subject = o.subject.empty() ? default_subject(take) : o.subject;
  frame.frame_rate_hz = static_cast<float>(take.rate_hz);
  std::vector<std::string> subjects;
  for (int k = 1; k <= o.subjects; ++k) {
    subjects.push_back(o.subjects == 1 ? subject : subject + "-" + std::to_string(k));
  }
  spdlog::info("{}: {} frames {}..{} at {:g} Hz, {} markers ({}, {}), subject '{}'{}", o.file, last - first + 1,
               first, last, take.rate_hz, take.point_count, take.processor,
               take.float_storage ? "float" : "int16", subjects.front(),
               o.subjects > 1 ? fmt::format(" to '{}' ({} subjects)", subjects.back(), o.subjects) : "");
  Pacer pacer(o.speed);
  std::uint64_t sent = 0;
  const double period_ns = 1e9 / take.rate_hz;
  std::vector<MarkerFrame> capture(subjects.size());
  fill_marker_frame(take, first - take.first_frame, frame);
  for (std::size_t k = 0; k < subjects.size(); ++k) capture[k] = frame, capture[k].subject = subjects[k];
  sink.set_subjects(capture, take.rate_hz);
  sink.wait_for_receiver(o.wait_s);
  do {
    pacer.restart();
    const auto start_ns = monotonic_ns();
    for (std::int64_t n = first; n <= last && !stop_requested(); ++n) {
      fill_marker_frame(take, n - take.first_frame, frame);
      const auto offset_ns = static_cast<std::uint64_t>(static_cast<double>(n - first) * period_ns);
      wait_serving(pacer, sink, offset_ns, start_ns, o.speed);
      frame.capture_time_ns = wall_clock_ns();
      for (std::size_t k = 0; k < subjects.size(); ++k) capture[k] = frame, capture[k].subject = subjects[k];
      sent += sink.send(capture, offset_ns);
    }
  } while (o.loop && !stop_requested());
  sink.finish();
  return sent;
}

// Frame number of a marker or pose message, for --start / --end on recordings.
std::optional<std::int64_t> frame_number_of(const RecordedMessage& m) {
  const ByteView bytes{m.payload.data(), m.payload.size()};
  switch (identify(bytes.data, bytes.size)) {
    case MessageKind::marker_frame: {
      MarkerFrame f;
      if (decode(bytes, f) == DecodeError::none) return f.frame_number;
      break;
    }
    case MessageKind::pose_frame: {
      PoseFrame f;
      if (decode(bytes, f) == DecodeError::none) return f.frame_number;
      break;
    }
    default: break;
  }
  return std::nullopt;
}

// --subjects N on a recording: each MarkerFrame sent as subjects NAME-1..NAME-N (its own subject's
// name, numbered), in place of the one; every other message as it was.
std::vector<RecordedMessage> copied_per_subject(const std::vector<RecordedMessage>& messages, int n) {
  std::vector<RecordedMessage> out;
  Encoder encoder;
  MarkerFrame f;
  for (const auto& m : messages) {
    const ByteView bytes{m.payload.data(), m.payload.size()};
    if (identify(bytes.data, bytes.size) != MessageKind::marker_frame || decode(bytes, f) != DecodeError::none) {
      out.push_back(m);
      continue;
    }
    const std::string subject = f.subject;
    for (int k = 1; k <= n; ++k) {
      f.subject = subject + "-" + std::to_string(k);
      const ByteView encoded = encoder.encode(f);
      out.push_back({m.receive_time_ns, topic(MessageKind::marker_frame, f.subject), {encoded.data, encoded.data + encoded.size}});
    }
  }
  return out;
}

std::vector<RecordedMessage> read_recording(const Options& o) {
  std::vector<RecordedMessage> messages;
  {
    RecordingReader reader(o.file);
    RecordedMessage m;
    while (reader.next(m)) {
      const auto n = frame_number_of(m);
      if (!n || (*n >= o.start && *n <= o.end)) messages.push_back(m);
    }
    if (reader.truncated_tail()) spdlog::warn("{}: the last message is cut off; replaying the rest", o.file);
  }
  if (messages.empty()) throw BadInputError(o.file + ": no messages to replay");
  if (o.subjects > 1) messages = copied_per_subject(messages, o.subjects);
  return messages;
}

std::uint64_t replay_recording(const Options& o, Publisher& pub) {
  const auto messages = read_recording(o);
  spdlog::info("{}: recording of {} messages over {:.1f} s", o.file, messages.size(),
               static_cast<double>(messages.back().receive_time_ns - messages.front().receive_time_ns) / 1e9);
  Pacer pacer(o.speed);
  std::uint64_t sent = 0;
  do {
    pacer.restart();
    for (const auto& m : messages) {
      if (stop_requested()) break;
      pacer.wait_until(m.receive_time_ns - messages.front().receive_time_ns);
      if (pub.send(m.topic, {m.payload.data(), m.payload.size()})) ++sent;
    }
  } while (o.loop && !stop_requested());
  return sent;
}

// A recording served by a capture system's server: its MarkerFrames, those of one frame number
// that follow each other as one capture frame; every other message is left out.
std::uint64_t serve_recording(const Options& o, FrameSink& sink) {
  std::vector<std::pair<std::uint64_t, std::vector<MarkerFrame>>> frames;  // receive time, subjects
  MarkerFrame f;
  for (const auto& m : read_recording(o)) {
    if (identify(m.payload.data(), m.payload.size()) != MessageKind::marker_frame ||
        decode({m.payload.data(), m.payload.size()}, f) != DecodeError::none)
      continue;
    if (frames.empty() || frames.back().second.front().frame_number != f.frame_number) frames.push_back({m.receive_time_ns, {}});
    frames.back().second.push_back(f);
  }
  if (frames.empty()) throw BadInputError(o.file + ": no MarkerFrames to serve");
  std::vector<MarkerFrame> first;  // each subject's first frame names its markers
  for (const auto& [t, subjects] : frames)
    for (const auto& s : subjects)
      if (std::none_of(first.begin(), first.end(), [&](const MarkerFrame& x) { return x.subject == s.subject; })) first.push_back(s);
  const double rate = first.front().frame_rate_hz > 0 ? first.front().frame_rate_hz : 120.0;
  spdlog::info("{}: {} capture frames of {} subject(s)", o.file, frames.size(), first.size());
  sink.set_subjects(first, rate);
  sink.wait_for_receiver(o.wait_s);
  Pacer pacer(o.speed);
  std::uint64_t sent = 0;
  std::vector<MarkerFrame> capture;
  do {
    pacer.restart();
    const auto start_ns = monotonic_ns();
    for (const auto& [t, subjects] : frames) {
      if (stop_requested()) break;
      const auto offset_ns = t - frames.front().first;
      wait_serving(pacer, sink, offset_ns, start_ns, o.speed);
      capture.clear();  // in the subjects' first order, as the server described them
      for (const auto& s : first)
        for (const auto& x : subjects)
          if (x.subject == s.subject && x.names.size() == s.names.size()) capture.push_back(x);
      if (!capture.empty()) sent += sink.send(capture, offset_ns);
    }
  } while (o.loop && !stop_requested());
  sink.finish();
  return sent;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Publishes a C3D take or a usolver recording as MarkerFrames at real-time rate.", "usolver-replay"};
  Options o;
  app.add_option("file", o.file, "C3D file or usolver recording")->required();
  app.add_option("--to", o.endpoint, "endpoint to bind")->capture_default_str();
  app.add_option("--rate", o.speed, "speed: 1 = real time, 2 = twice as fast, 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_flag("--loop", o.loop, "start over at the end until stopped");
  app.add_option("--start", o.start, "first frame number to send (C3D frame numbers)");
  app.add_option("--end", o.end, "last frame number to send");
  app.add_option("--subject", o.subject, "subject name (default: the labels' prefix, else the file name)");
  app.add_option("--wait", o.wait_s, "seconds to wait for a first subscriber (0 = none)")->capture_default_str();
  app.add_option("--subjects", o.subjects, "send each frame as this many subjects, SUBJECT-1..SUBJECT-N (a C3D take; a "
                 "recording's MarkerFrames each as their own subject numbered): a load test's actors")->check(CLI::Range(1, 1024))->capture_default_str();
  app.add_option("--serve", o.serve, "serve the frames as a capture system does instead of publishing MarkerFrames: natnet (a "
                 "NatNet server, as OptiTrack Motive; unicast to each client) or qtm (a QTM RT server, as Qualisys QTM)")
      ->check(CLI::IsMember({"natnet", "qtm"}));
  app.add_option("--port", o.port, "with --serve: the port (default NatNet's command port 1510, QTM's 22223)")->check(CLI::Range(1, 65535));
  app.add_option("--bind", o.bind, "with --serve: the address to serve on (IPv4; loopback unless told otherwise)")->capture_default_str();
  CurveFlags curve;
  curve.add_client_flags(app);
  return tool_main(app, argc, argv, [&] {
    if (!std::filesystem::exists(o.file)) throw BadInputError(o.file + ": no such file");
    const bool recording = is_recording(o.file);
    std::optional<C3dTake> take;
    if (!recording) take = read_c3d(o.file);  // a broken file is reported before anything binds
    std::uint64_t sent = 0;
    if (!o.serve.empty()) {
      std::unique_ptr<FrameSink> sink;
      if (o.serve == "natnet") sink = std::make_unique<NatNetSink>(NatNetServerOptions{o.bind, static_cast<std::uint16_t>(o.port ? o.port : 1510)});
      else sink = std::make_unique<QtmSink>(QtmServerOptions{o.bind, static_cast<std::uint16_t>(o.port ? o.port : 22223)});
      sent = recording ? serve_recording(o, *sink) : replay_c3d(o, *take, *sink);
      spdlog::info("served {} frames", sent);
      return exit_ok;
    }
    zmq::context_t context(1);
    Publisher pub(context, o.endpoint, curve.security());
    if (recording) {
      wait_for_subscriber(pub, o.wait_s);
      sent = replay_recording(o, pub);
    } else {
      ZmqSink sink(pub);
      sent = replay_c3d(o, *take, sink);
    }
    spdlog::info("sent {} messages", sent);
    return exit_ok;
  });
}
