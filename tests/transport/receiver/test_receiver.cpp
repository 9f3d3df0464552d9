#include "usolver/receiver/receiver.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <thread>
#include <zmq.hpp>

#include "test_paths.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/wire/message_kind.hpp"
#include "usolver/transport/publisher.hpp"

using namespace usolver;
using namespace std::chrono_literals;

namespace {

SkeletonDefinition definition(const std::string& subject, float bone_mm) {
  SkeletonDefinition d;
  d.subject = subject;
  d.solver = "test";
  d.joint_names = {"root", "lowerback"};
  d.parents = {-1, 0};
  d.rest_offsets = {{0, 0, 0}, {0, 0, bone_mm}};
  d.version = skeleton_version(d);
  return d;
}

PoseFrame pose(const std::string& subject, std::int64_t n, std::uint64_t version) {
  PoseFrame p;
  p.subject = subject;
  p.frame_number = n;
  p.skeleton_version = version;
  const std::uint64_t base = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::system_clock::now().time_since_epoch()).count() - 10'000'000;  // 10 ms ago
  p.receive_time_ns = base + 1'000'000;
  p.solve_start_ns = base + 1'500'000;   // 0.5 ms queued for the solve thread
  p.publish_time_ns = base + 3'000'000;  // 2 ms in the pipeline
  p.joints.resize(2);
  p.joints[0].global_translation.x = static_cast<float>(n);
  p.confidence = {1.f, 1.f};
  return p;
}

// A stand-in for usolver-live's publish side: sends what the test says, and answers
// subscriptions with the skeleton it holds, as the real one does.
struct FakeLive {
  zmq::context_t ctx{1};
  std::unique_ptr<Publisher> pub;
  Encoder enc;
  std::uint64_t started_ns;

  FakeLive(const std::string& endpoint, std::uint64_t started) : pub(std::make_unique<Publisher>(ctx, endpoint)), started_ns(started) {}
  void send(const SkeletonDefinition& d) { pub->send(topic(MessageKind::skeleton_definition, d.subject), enc.encode(d)); }
  void send(const PoseFrame& p) { pub->send(topic(MessageKind::pose_frame, p.subject), enc.encode(p)); }
  void send_status(const std::string& name = "live", std::uint64_t started = 0) {
    StatusReport s;
    s.solver = "test";
    s.started_ns = started ? started : started_ns;
    pub->send(topic(MessageKind::status, name), enc.encode(s));
  }
  int wait_for_subscriptions(std::chrono::milliseconds patience = 2000ms) {
    int n = 0;
    for (auto end = std::chrono::steady_clock::now() + patience; n == 0 && std::chrono::steady_clock::now() < end;) {
      n = pub->take_new_subscriptions();
      std::this_thread::sleep_for(5ms);
    }
    return n;
  }
};

// A receiver connected to a FakeLive on a fresh endpoint.
struct Rig {
  test::ScratchDir dir;
  std::string endpoint = "ipc://" + (dir / "live.ipc");
  std::unique_ptr<FakeLive> live;
  Receiver r;

  explicit Rig(const std::string& subject = "", std::chrono::milliseconds reconnect_after = 2000ms)
      : live(std::make_unique<FakeLive>(endpoint, 111)), r({endpoint, subject, reconnect_after}) {
    connected();
  }
  void connected() {
    EXPECT_GT(live->wait_for_subscriptions(), 0);
    std::this_thread::sleep_for(100ms);
  }
};

// Polls until `done` or the patience runs out.
template <typename Done>
bool poll_until(Receiver& r, Done done, std::chrono::milliseconds patience = 3000ms) {
  for (auto end = std::chrono::steady_clock::now() + patience; std::chrono::steady_clock::now() < end;) {
    r.poll(20ms);
    if (done()) return true;
  }
  return false;
}

}  // namespace

TEST(Receiver, KeepsEachSubjectsSkeletonAndLatestPose) {
  Rig rig;
  auto& live = *rig.live;
  auto& r = rig.r;
  const auto a = definition("Bastian", 100), b = definition("Anna", 120);
  live.send(a);
  live.send(b);
  for (int n = 1; n <= 5; ++n) live.send(pose("Bastian", n, a.version));
  auto unstamped = pose("Anna", 7, b.version);
  unstamped.solve_start_ns = 0;  // an engine that does not say when it solved
  live.send(unstamped);
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 6; }));
  ASSERT_NE(r.skeleton("Bastian"), nullptr);
  EXPECT_EQ(r.skeleton("Bastian")->version, a.version);
  EXPECT_EQ(r.latest_pose("Bastian")->frame_number, 5);
  EXPECT_EQ(r.latest_pose("Anna")->frame_number, 7);
  EXPECT_EQ(r.subjects(), (std::vector<std::string>{"Anna", "Bastian"}));
  EXPECT_EQ(&r.subjects(), &r.subjects());  // the receiver's own list, not a copy per call
  EXPECT_EQ(r.counters().poses_without_skeleton, 0u);
  EXPECT_EQ(r.counters().dropped, 0u);
  ASSERT_EQ(r.pipeline_latency_ms().size(), 6u);
  EXPECT_DOUBLE_EQ(r.pipeline_latency_ms()[0], 2.0);
  ASSERT_EQ(r.waiting_latency_ms().size(), 5u);  // the unstamped pose counts in the total only
  EXPECT_DOUBLE_EQ(r.waiting_latency_ms()[0], 0.5);
  EXPECT_DOUBLE_EQ(r.solving_latency_ms()[4], 1.5);
  EXPECT_EQ(r.latest_pose("nobody"), nullptr);
}

TEST(Receiver, OneSubjectOnlyWhenAsked) {
  Rig rig("Bastian");
  auto& live = *rig.live;
  auto& r = rig.r;
  const auto a = definition("Bastian", 100), b = definition("Bastian2", 100);
  live.send(b);
  live.send(pose("Bastian2", 1, b.version));  // the topic prefix matches; the subject does not
  live.send(a);
  live.send(pose("Bastian", 1, a.version));
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 1; }));
  EXPECT_EQ(r.subjects(), (std::vector<std::string>{"Bastian"}));
}

TEST(Receiver, ANewSkeletonVersionIsFetchedFromThePublisher) {
  Rig rig;
  auto& live = *rig.live;
  auto& r = rig.r;
  const auto v1 = definition("Bastian", 100), v2 = definition("Bastian", 140);
  live.send(v1);
  live.send(pose("Bastian", 1, v1.version));
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 1; }));
  live.pub->take_new_subscriptions();  // forget the subscriptions made at connect time
  live.send(pose("Bastian", 2, v2.version));  // the solver's skeleton changed; its definition was lost
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 2; }));
  EXPECT_EQ(r.counters().poses_without_skeleton, 1u);
  EXPECT_EQ(r.counters().skeleton_requests, 1u);
  ASSERT_GT(live.wait_for_subscriptions(), 0);  // the receiver asked again...
  live.send(v2);                                // ...and the publisher answers with the definition
  ASSERT_TRUE(poll_until(r, [&] { return r.skeleton("Bastian")->version == v2.version; }));
  EXPECT_EQ(r.counters().skeleton_updates, 2u);
}

TEST(Receiver, RecoversWhenThePublisherRestarts) {
  Rig rig("", 300ms);
  auto& live = rig.live;
  auto& r = rig.r;
  const auto d = definition("Bastian", 100);
  live->send(d);
  live->send_status();
  for (int n = 100; n < 110; ++n) live->send(pose("Bastian", n, d.version));
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 10; }));
  live.reset();  // usolver-live goes away...
  for (int i = 0; i < 30; ++i) r.poll(20ms);  // ...long enough for the receiver to rebuild its socket
  live = std::make_unique<FakeLive>(rig.endpoint, 222);  // ...and comes back, on the same endpoint
  rig.connected();
  live->send(d);
  live->send_status();
  for (int n = 1; n <= 10; ++n) live->send(pose("Bastian", n, d.version));
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 20; }));
  EXPECT_EQ(r.counters().publisher_restarts, 1u);
  EXPECT_GE(r.counters().reconnects, 1u);
  EXPECT_EQ(r.counters().dropped, 0u);  // the new run's frame numbers are not a gap
  EXPECT_EQ(r.latest_pose("Bastian")->frame_number, 10);
}

// Sharded workers behind usolver-proxy (issue 21): each publishes its own Status with its own start
// time, which is no restart; a restart is one publisher's start time changing.
TEST(Receiver, EachPublisherHasItsOwnStatus) {
  Rig rig;
  auto& live = *rig.live;
  auto& r = rig.r;
  for (int i = 0; i < 3; ++i) {
    live.send_status("live-0", 1000);
    live.send_status("live-1", 2000);
  }
  ASSERT_TRUE(poll_until(r, [&] { return r.statuses().size() == 2u && r.counters().rejected == 0; }));
  for (int i = 0; i < 10; ++i) r.poll(10ms);
  EXPECT_EQ(r.counters().publisher_restarts, 0u);
  EXPECT_EQ(r.statuses().at("live-0").started_ns, 1000u);
  EXPECT_EQ(r.statuses().at("live-1").started_ns, 2000u);
  live.send_status("live-1", 3000);  // worker 1 restarted
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().publisher_restarts == 1u; }));
  EXPECT_EQ(r.status()->started_ns, 3000u);  // the latest, of any publisher
}

TEST(Receiver, BadMessagesAreCountedAndReceivingGoesOn) {
  Rig rig;
  auto& live = *rig.live;
  auto& r = rig.r;
  const std::uint8_t junk[] = {1, 2, 3, 4, 'U', 'P', 'S', 'F', 9, 9};
  live.pub->send("pose/Bastian", {junk, sizeof junk});
  const auto d = definition("Bastian", 100);
  live.send(d);
  live.send(pose("Bastian", 1, d.version));
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 1; }));
  EXPECT_EQ(r.counters().rejected, 1u);
}

// Issue 21, finding 4: bit-flipped frame numbers gave dropped = 4.8e18, and flipped timestamps a
// latency of 1.8e13 ms (an unsigned wrap). Both are counted, not trusted.
TEST(Receiver, WildFrameNumbersAndTimestampsAreCountedNotTrusted) {
  Rig rig;
  auto& live = *rig.live;
  auto& r = rig.r;
  const auto a = definition("Bastian", 100);
  live.send(a);
  constexpr auto hi = std::numeric_limits<std::int64_t>::max();
  for (const std::int64_t n : {std::int64_t{-100}, hi, std::int64_t{1}, std::int64_t{4}}) live.send(pose("Bastian", n, a.version));
  auto future = pose("Bastian", 5, a.version);
  future.receive_time_ns = future.publish_time_ns + 1;  // received after it was published
  live.send(future);
  auto far = pose("Bastian", 6, a.version);
  far.publish_time_ns = std::numeric_limits<std::uint64_t>::max();
  live.send(far);
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 6; }));
  EXPECT_EQ(r.counters().dropped, 2u);          // frames 2 and 3 only
  EXPECT_EQ(r.counters().source_restarts, 2u);  // -100 -> INT64_MAX, INT64_MAX -> 1
  EXPECT_EQ(r.counters().implausible_times, 2u);
  ASSERT_EQ(r.pipeline_latency_ms().size(), 4u);
  for (const double ms : r.pipeline_latency_ms()) EXPECT_DOUBLE_EQ(ms, 2.0);
}

// Issue 30, finding 6: after a 30-s proxy outage a receiver got up to 1,649 poses per subject, up
// to 30.2 s old, in a burst. A pose published over max_pose_age ago is counted stale, not handed on.
TEST(Receiver, PosesPublishedLongAgoAreStaleNotLive) {
  Rig rig;
  auto& live = *rig.live;
  auto& r = rig.r;
  const auto a = definition("Bastian", 100);
  live.send(a);
  for (int n = 1; n <= 5; ++n) {
    auto old = pose("Bastian", n, a.version);
    old.publish_time_ns -= 30'000'000'000ull;  // 30 s before now
    live.send(old);
  }
  live.send(pose("Bastian", 6, a.version));
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 1; }));
  EXPECT_EQ(r.counters().stale, 5u);
  ASSERT_NE(r.latest_pose("Bastian"), nullptr);
  EXPECT_EQ(r.latest_pose("Bastian")->frame_number, 6);
  EXPECT_EQ(r.counters().dropped, 0u);  // stale frames are not gaps as well
}

// Issue 30, finding "duplicate shard": a second worker on a shard already served went unnoticed,
// each of its Status messages read as a restart of the first. A restart starts later; an older
// start, or the one a restart replaced coming back, is a second publisher.
TEST(Receiver, ASecondPublisherUnderOneNameIsNotARestart) {
  Rig rig;
  auto& live = *rig.live;
  auto& r = rig.r;
  live.send_status("live-0", 111);
  ASSERT_TRUE(poll_until(r, [&] { return r.status() != nullptr; }));
  for (int i = 0; i < 3; ++i) {
    live.send_status("live-0", 222);  // the second worker (started later)
    live.send_status("live-0", 111);  // the first, still there
  }
  live.send_status("live-0", 90);     // a third, started before both
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().duplicate_publishers >= 4; }));
  EXPECT_EQ(r.counters().publisher_restarts, 1u) << "only the first sight of the second one looks like a restart";
  EXPECT_EQ(r.duplicate_publisher(), "live-0");
  live.send_status("live-0", 333);  // a real restart still counts
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().publisher_restarts == 2; }));
}

// Issue 21, finding 4: the latency samples of an engine that runs all day stay bounded.
TEST(Receiver, LatencySamplesAreBoundedToTheNewest) {
  test::ScratchDir dir;
  const std::string endpoint = "ipc://" + (dir / "live.ipc");
  FakeLive live(endpoint, 111);
  ReceiverOptions o;
  o.endpoint = endpoint;
  o.latency_samples = 10;
  Receiver r(o);
  ASSERT_GT(live.wait_for_subscriptions(), 0);
  std::this_thread::sleep_for(100ms);
  const auto a = definition("Bastian", 100);
  live.send(a);
  for (int n = 1; n <= 95; ++n) {
    auto p = pose("Bastian", n, a.version);
    p.publish_time_ns = p.receive_time_ns + static_cast<std::uint64_t>(n) * 1'000'000;  // n ms
    live.send(p);
  }
  ASSERT_TRUE(poll_until(r, [&] { return r.counters().poses == 95; }));
  const auto& ms = r.pipeline_latency_ms();
  EXPECT_GE(ms.size(), 10u);
  EXPECT_LE(ms.size(), 20u);
  EXPECT_DOUBLE_EQ(ms.back(), 95.0);  // the newest last, in order
  EXPECT_DOUBLE_EQ(ms.front(), 95.0 - static_cast<double>(ms.size()) + 1);
}
