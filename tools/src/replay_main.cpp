// usolver-replay: publishes a C3D take or a recording as a capture system would.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <thread>
#include <zmq.hpp>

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

std::uint64_t replay_c3d(const Options& o, const C3dTake& take, Publisher& pub) {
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
  std::vector<std::string> subjects, topics;
  for (int k = 1; k <= o.subjects; ++k) {
    subjects.push_back(o.subjects == 1 ? subject : subject + "-" + std::to_string(k));
    topics.push_back(topic(MessageKind::marker_frame, subjects.back()));
  }
  spdlog::info("{}: {} frames {}..{} at {:g} Hz, {} markers ({}, {}), subject '{}'{}", o.file, last - first + 1,
               first, last, take.rate_hz, take.point_count, take.processor,
               take.float_storage ? "float" : "int16", subjects.front(),
               o.subjects > 1 ? fmt::format(" to '{}' ({} subjects)", subjects.back(), o.subjects) : "");
  Encoder encoder;
  Pacer pacer(o.speed);
  std::uint64_t sent = 0;
  const double period_ns = 1e9 / take.rate_hz;
  do {
    pacer.restart();
    for (std::int64_t n = first; n <= last && !stop_requested(); ++n) {
      fill_marker_frame(take, n - take.first_frame, frame);
      pacer.wait_until(static_cast<std::uint64_t>(static_cast<double>(n - first) * period_ns));
      frame.capture_time_ns = wall_clock_ns();
      for (std::size_t k = 0; k < subjects.size(); ++k) {
        frame.subject = subjects[k];
        if (pub.send(topics[k], encoder.encode(frame))) ++sent;
      }
    }
  } while (o.loop && !stop_requested());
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

std::uint64_t replay_recording(const Options& o, Publisher& pub) {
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
  CurveFlags curve;
  curve.add_client_flags(app);
  return tool_main(app, argc, argv, [&] {
    if (!std::filesystem::exists(o.file)) throw BadInputError(o.file + ": no such file");
    const bool recording = is_recording(o.file);
    std::optional<C3dTake> take;
    if (!recording) take = read_c3d(o.file);  // a broken file is reported before anything binds
    zmq::context_t context(1);
    Publisher pub(context, o.endpoint, curve.security());
    wait_for_subscriber(pub, o.wait_s);
    const auto sent = recording ? replay_recording(o, pub) : replay_c3d(o, *take, pub);
    spdlog::info("sent {} messages", sent);
    return exit_ok;
  });
}
