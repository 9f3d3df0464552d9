#include "usolver/receiver/receiver.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <zmq.hpp>

#include "usolver/core/clock.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/wire/message_kind.hpp"
#include "usolver/transport/subscriber.hpp"

namespace usolver {
namespace {

constexpr std::uint64_t skeleton_request_interval_ns = 250'000'000;
constexpr double max_plausible_latency_ns = 60e9;  // beyond a minute a timestamp is wrong, not late
constexpr std::size_t max_publishers = 256;          // Status names kept (sharded workers)

struct SubjectState {
  std::optional<std::int64_t> last_frame;
  std::optional<PoseFrame> latest;
  std::optional<SkeletonDefinition> skeleton;
  std::uint64_t last_request_ns = 0;
};

}  // namespace

struct Receiver::Impl {
  ReceiverOptions options;
  zmq::context_t context{1};
  std::unique_ptr<Subscriber> subscriber;
  ReceivedMessage message;
  PoseFrame pose;
  SkeletonDefinition definition;
  StatusReport incoming_status;
  std::map<std::string, StatusReport> statuses;  // by publisher name
  std::map<std::string, std::uint64_t> replaced_starts;  // by publisher name: the start time a restart replaced
  const StatusReport* status = nullptr;          // the latest, in statuses
  std::string duplicate_publisher;               // the name two publishers were last seen under
  std::map<std::string, SubjectState> subjects;
  std::vector<std::string> subject_names;  // the map's keys in order, kept for subjects()
  std::string last_subject;
  ReceiverCounters counters;
  std::vector<double> pipeline_ms, end_to_end_ms, waiting_ms, solving_ms;
  std::uint64_t last_message_ns = 0;  // monotonic; 0 = nothing since the socket was made
  std::uint64_t refused_before = 0;   // refused handshakes of the sockets before this one

  explicit Impl(ReceiverOptions o) : options(std::move(o)) { connect(); }

  SubjectState& subject_state(const std::string& name) {
    const auto [it, added] = subjects.try_emplace(name);
    if (added) subject_names.insert(std::lower_bound(subject_names.begin(), subject_names.end(), name), name);
    return it->second;
  }

  std::string topic_of(MessageKind kind) const {
    return options.subject.empty() ? topic_prefix(kind) : topic(kind, options.subject);
  }

  void connect() {
    if (subscriber) refused_before += subscriber->refused_handshakes();
    subscriber.reset();
    SocketSecurity security;
    if (!options.curve_server_key.empty())
      security = SocketSecurity::curve_client({options.curve_public_key, options.curve_secret_key}, options.curve_server_key);
    subscriber = std::make_unique<Subscriber>(
        context, options.endpoint,
        std::vector<std::string>{topic_of(MessageKind::skeleton_definition), topic_of(MessageKind::pose_frame),
                                 topic_prefix(MessageKind::status)},
        security);
    last_message_ns = 0;
  }

  bool wanted(const std::string& subject) const { return options.subject.empty() || subject == options.subject; }

  // The newest options.latency_samples samples, oldest first: memory stays bounded in an engine
  // that runs all day (the oldest are dropped a whole window at a time, so a push is O(1) amortised).
  void keep(std::vector<double>& samples, double ms) const {
    if (samples.size() >= 2 * options.latency_samples)
      samples.erase(samples.begin(), samples.end() - static_cast<std::ptrdiff_t>(options.latency_samples) + 1);
    samples.push_back(ms);
  }

  ReceiverEvent on_pose() {
    if (decode(message.bytes(), pose) != DecodeError::none) return reject();
    if (!wanted(pose.subject)) return ReceiverEvent::none;
    auto& s = subject_state(pose.subject);
    last_subject = pose.subject;
    if (s.last_frame) {
      // Frame numbers are untrusted: the distance is taken in uint64 (no overflow), and a jump
      // ahead larger than any real gap is a restart, never 10^18 dropped frames.
      const std::uint64_t ahead = static_cast<std::uint64_t>(pose.frame_number) - static_cast<std::uint64_t>(*s.last_frame);
      if (pose.frame_number == *s.last_frame) ++counters.repeated;
      else if (pose.frame_number > *s.last_frame && ahead - 1 <= options.max_gap_frames) counters.dropped += ahead - 1;
      else ++counters.source_restarts;  // usolver-live never publishes a subject's frames backwards
    }
    s.last_frame = pose.frame_number;
    // A pose published long ago (queued while a proxy was away, say) is no live pose: counted,
    // never handed on. Both clocks are wall clocks: hosts on one stage agree to well under it.
    const auto max_age_ns = static_cast<std::uint64_t>(options.max_pose_age.count()) * 1'000'000;
    if (max_age_ns && pose.publish_time_ns && pose.publish_time_ns < message.receive_time_ns &&
        message.receive_time_ns - pose.publish_time_ns > max_age_ns) {
      ++counters.stale;
      return ReceiverEvent::none;
    }
    ++counters.poses;
    if (!s.skeleton || s.skeleton->version != pose.skeleton_version) {
      ++counters.poses_without_skeleton;
      const auto now = monotonic_ns();
      if (now - s.last_request_ns >= skeleton_request_interval_ns) {  // ask the publisher again
        subscriber->resubscribe(topic(MessageKind::skeleton_definition, pose.subject));
        s.last_request_ns = now;
        ++counters.skeleton_requests;
      }
    }
    // Timestamps are untrusted too: a pose from the future or the far past is counted, not
    // averaged into latency (an unsigned wrap once reported 1.8e13 ms).
    // Differences in integers first: a double holds today's epoch nanoseconds only to 256 ns.
    auto ns_between = [](std::uint64_t from, std::uint64_t to) { return static_cast<double>(static_cast<std::int64_t>(to - from)); };
    const double pipeline = ns_between(pose.receive_time_ns, pose.publish_time_ns);
    const double end_to_end = ns_between(pose.capture_time_ns, message.receive_time_ns);
    const bool pipeline_ok = pipeline >= 0 && pipeline <= max_plausible_latency_ns;
    const bool end_to_end_ok = pose.capture_time_ns != 0 && std::abs(end_to_end) <= max_plausible_latency_ns;  // 0: unknown
    if (!pipeline_ok || (pose.capture_time_ns != 0 && !end_to_end_ok)) ++counters.implausible_times;
    if (pipeline_ok) {
      keep(pipeline_ms, pipeline / 1e6);
      if (end_to_end_ok) keep(end_to_end_ms, end_to_end / 1e6);
      if (pose.solve_start_ns >= pose.receive_time_ns && pose.publish_time_ns >= pose.solve_start_ns) {
        keep(waiting_ms, static_cast<double>(pose.solve_start_ns - pose.receive_time_ns) / 1e6);
        keep(solving_ms, static_cast<double>(pose.publish_time_ns - pose.solve_start_ns) / 1e6);
      }
    }
    if (s.latest) std::swap(*s.latest, pose);  // keeps both buffers: no allocation in steady state
    else s.latest = pose;
    return ReceiverEvent::pose;
  }

  ReceiverEvent on_skeleton() {
    if (decode(message.bytes(), definition) != DecodeError::none) return reject();
    if (!wanted(definition.subject)) return ReceiverEvent::none;
    auto& s = subject_state(definition.subject);
    last_subject = definition.subject;
    if (!s.skeleton || s.skeleton->version != definition.version) {
      s.skeleton = definition;
      ++counters.skeleton_updates;
    }
    return ReceiverEvent::skeleton;
  }

  ReceiverEvent on_status() {
    if (decode(message.bytes(), incoming_status) != DecodeError::none) return reject();
    const std::string prefix = topic_prefix(MessageKind::status);
    if (message.topic.compare(0, prefix.size(), prefix) != 0) return reject();
    const std::string publisher = message.topic.substr(prefix.size());
    if (statuses.size() >= max_publishers && !statuses.count(publisher)) return reject();  // bounded under any input
    const auto [it, first] = statuses.try_emplace(publisher);
    // Per publisher: sharded workers each have their own start time, which is no restart. A
    // restart starts later; a start time older than the current one, or the one a restart
    // replaced coming back, is a second publisher under the same name (a second worker on an
    // already served shard): counted, and never taken for a restart.
    const std::uint64_t current = it->second.started_ns, incoming = incoming_status.started_ns;
    if (!first && current != 0 && incoming != current) {
      const auto replaced = replaced_starts.find(publisher);
      if (incoming < current || (replaced != replaced_starts.end() && replaced->second == incoming)) {
        ++counters.duplicate_publishers;
        duplicate_publisher = publisher;
        return ReceiverEvent::status;
      }
      replaced_starts[publisher] = current;
    }
    const bool restarted = !first && current != 0 && incoming != current;
    std::swap(it->second, incoming_status);
    status = &it->second;
    if (!restarted) return ReceiverEvent::status;
    ++counters.publisher_restarts;
    for (auto& [name, s] : subjects) s.last_frame.reset();  // a new run's frame numbers
    return ReceiverEvent::publisher_restarted;
  }

  ReceiverEvent reject() {
    ++counters.rejected;
    return ReceiverEvent::rejected;
  }

  ReceiverEvent poll(std::chrono::milliseconds timeout) {
    const auto now = monotonic_ns();
    if (last_message_ns && now - last_message_ns >= static_cast<std::uint64_t>(options.reconnect_after.count()) * 1'000'000) {
      connect();  // ZeroMQ reconnects by itself; a fresh socket also survives a half-open TCP peer
      ++counters.reconnects;
    }
    const bool got = subscriber->receive(message, timeout);
    counters.refused_handshakes = refused_before + subscriber->refused_handshakes();
    if (!got) return ReceiverEvent::none;
    last_message_ns = monotonic_ns();
    switch (identify(message.payload.data(), message.payload.size())) {
      case MessageKind::pose_frame: return on_pose();
      case MessageKind::skeleton_definition: return on_skeleton();
      case MessageKind::status: return on_status();
      default: return reject();
    }
  }
};

Receiver::Receiver(ReceiverOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
Receiver::~Receiver() = default;
Receiver::Receiver(Receiver&&) noexcept = default;
Receiver& Receiver::operator=(Receiver&&) noexcept = default;

ReceiverEvent Receiver::poll(std::chrono::milliseconds timeout) { return impl_->poll(timeout); }
const std::string& Receiver::last_subject() const noexcept { return impl_->last_subject; }

const std::vector<std::string>& Receiver::subjects() const noexcept { return impl_->subject_names; }

const PoseFrame* Receiver::latest_pose(const std::string& subject) const {
  const auto it = impl_->subjects.find(subject);
  return it != impl_->subjects.end() && it->second.latest ? &*it->second.latest : nullptr;
}

const SkeletonDefinition* Receiver::skeleton(const std::string& subject) const {
  const auto it = impl_->subjects.find(subject);
  return it != impl_->subjects.end() && it->second.skeleton ? &*it->second.skeleton : nullptr;
}

const StatusReport* Receiver::status() const { return impl_->status; }
const std::map<std::string, StatusReport>& Receiver::statuses() const noexcept { return impl_->statuses; }
const std::string& Receiver::duplicate_publisher() const noexcept { return impl_->duplicate_publisher; }
const ReceiverCounters& Receiver::counters() const noexcept { return impl_->counters; }
const std::vector<double>& Receiver::pipeline_latency_ms() const noexcept { return impl_->pipeline_ms; }
const std::vector<double>& Receiver::end_to_end_latency_ms() const noexcept { return impl_->end_to_end_ms; }
const std::vector<double>& Receiver::waiting_latency_ms() const noexcept { return impl_->waiting_ms; }
const std::vector<double>& Receiver::solving_latency_ms() const noexcept { return impl_->solving_ms; }

}  // namespace usolver
