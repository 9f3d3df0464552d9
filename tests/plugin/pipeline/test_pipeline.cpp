#include "usolver/plugin/pipeline.hpp"

#include "usolver/plugin/solve_engine.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <zmq.hpp>

#include "mean_solver.hpp"
#include "test_paths.hpp"
#include "usolver/wire/codec.hpp"
#include "usolver/wire/message_kind.hpp"
#include "usolver/transport/publisher.hpp"
#include "usolver/transport/subscriber.hpp"

using namespace usolver;
using usolver::test::MeanSolver;
using namespace std::chrono_literals;

namespace {

MarkerFrame marker_frame(std::int64_t n, float x) {
  MarkerFrame f;
  f.subject = "Bastian";
  f.frame_number = n;
  f.names = {"Bastian:A", "Bastian:B", "RBAC-1"};
  f.positions_mm = {{x, 0, 0}, {x, 0, 0}, {0, 0, 0}};
  f.validity.assign(3, MarkerValidity::valid);
  return f;
}

struct Rig {
  test::ScratchDir dir;
  std::string in = "ipc://" + (dir / "in.ipc"), out = "ipc://" + (dir / "out.ipc");
  zmq::context_t ctx{1};
  Publisher source{ctx, in};
  std::unique_ptr<Pipeline> pipeline;
  std::unique_ptr<Subscriber> receiver;
  Encoder enc;

  explicit Rig(std::unique_ptr<PoseSolver> solver) {
    PipelineOptions o;
    o.in_endpoint = in;
    o.out_endpoint = out;
    o.status_period_ns = 100'000'000;
    pipeline = std::make_unique<Pipeline>(std::make_unique<SolveEngine>(std::move(solver), EngineOptions{}), o);
    pipeline->start();
    receiver = std::make_unique<Subscriber>(ctx, out);
    // Wait until the pipeline subscribed to the source and the receiver is connected.
    for (int i = 0; i < 400 && source.take_new_subscriptions() == 0; ++i) std::this_thread::sleep_for(5ms);
    std::this_thread::sleep_for(200ms);
  }
  // Sends one frame, then pauses so the solve stage sees frames one at a time (no skipping).
  void send(const MarkerFrame& f, std::chrono::milliseconds pause = 20ms) {
    ASSERT_TRUE(source.send(topic(MessageKind::marker_frame, f.subject), enc.encode(f)));
    std::this_thread::sleep_for(pause);
  }
  void send_raw(const std::vector<std::uint8_t>& b) { ASSERT_TRUE(source.send("marker/Bastian", {b.data(), b.size()})); }

  std::vector<PoseFrame> receive_poses(std::size_t expected, std::chrono::milliseconds patience = 3000ms) {
    std::vector<PoseFrame> poses;
    ReceivedMessage m;
    PoseFrame p;
    const auto deadline = std::chrono::steady_clock::now() + patience;
    while (poses.size() < expected && std::chrono::steady_clock::now() < deadline)
      if (receiver->receive(m, 50ms) && identify(m.payload.data(), m.payload.size()) == MessageKind::pose_frame &&
          decode(m.bytes(), p) == DecodeError::none)
        poses.push_back(p);
    return poses;
  }
};

}  // namespace

TEST(Pipeline, SolvesEveryFrameInOrderAndStampsIt) {
  Rig rig(std::make_unique<MeanSolver>());
  for (int n = 1; n <= 50; ++n) rig.send(marker_frame(n, float(n)));
  const auto poses = rig.receive_poses(50);
  // Latest wins: a solve thread starved of CPU can find two frames queued and solve only the
  // newer; every frame is then either published, in order, or counted as skipped.
  ASSERT_GE(poses.size(), 40u);
  EXPECT_EQ(poses.back().frame_number, 50);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(poses[i].frame_number, poses[i - 1].frame_number);
    }
    EXPECT_FLOAT_EQ(poses[i].joints[0].global_translation.x, float(poses[i].frame_number));
    EXPECT_EQ(poses[i].subject, "Bastian");
    EXPECT_GE(poses[i].publish_time_ns, poses[i].solve_start_ns);
    EXPECT_GE(poses[i].solve_start_ns, poses[i].receive_time_ns);
  }
  rig.pipeline->stop();
  const auto c = rig.pipeline->counters();
  EXPECT_EQ(c.frames_in, 50u);
  EXPECT_EQ(c.frames_out, poses.size());
  EXPECT_EQ(c.frames_out + c.skipped, 50u);
  EXPECT_EQ(c.unknown_labels, 50u);  // RBAC-1 in every frame, ignored
}

TEST(Pipeline, BadBuffersAreCountedAndTheStreamGoesOn) {
  Rig rig(std::make_unique<MeanSolver>());
  rig.send(marker_frame(1, 1));
  rig.send_raw({1, 2, 3});                                  // garbage
  auto good = rig.enc.encode(marker_frame(2, 2));
  rig.send_raw(std::vector<std::uint8_t>(good.data, good.data + good.size / 2));  // truncated
  PoseFrame not_markers;
  auto pose_bytes = rig.enc.encode(not_markers);
  rig.send_raw(std::vector<std::uint8_t>(pose_bytes.data, pose_bytes.data + pose_bytes.size));  // wrong kind
  auto nan_frame = marker_frame(3, 3);
  nan_frame.positions_mm[1].x = std::nanf("");
  rig.send(nan_frame);
  rig.send(marker_frame(3, 9));  // repeated frame number
  rig.send(marker_frame(6, 6));  // gap of two
  const auto poses = rig.receive_poses(3);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_FLOAT_EQ(poses[1].joints[0].global_translation.x, 3.f);  // NaN marker left out
  EXPECT_FLOAT_EQ(poses[1].quality, 0.5f);
  EXPECT_EQ(poses[2].frame_number, 6);
  rig.pipeline->stop();
  const auto c = rig.pipeline->counters();
  EXPECT_EQ(c.rejected, 3u);
  EXPECT_EQ(c.non_finite, 1u);
  EXPECT_EQ(c.duplicates, 1u);
  EXPECT_EQ(c.dropped, 3u);  // frame 2 (its buffer was truncated), 4 and 5
}

// Issue 21, finding 5: a payload's subject no longer silently overrides the topic its
// subscribers filtered on, and the empty subject is refused.
TEST(Pipeline, AFrameMustBeItsTopicsSubjectAndHaveOne) {
  Rig rig(std::make_unique<MeanSolver>());
  rig.send(marker_frame(1, 1));
  const auto other = rig.enc.encode(marker_frame(2, 2));
  ASSERT_TRUE(rig.source.send("marker/Anna", other));  // Bastian's frame under Anna's topic
  auto nameless = marker_frame(3, 3);
  nameless.subject = "";
  const auto bytes = rig.enc.encode(nameless);
  ASSERT_TRUE(rig.source.send("marker/", bytes));
  rig.send(marker_frame(4, 4));
  const auto poses = rig.receive_poses(2);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[1].frame_number, 4);
  rig.pipeline->stop();
  EXPECT_EQ(rig.pipeline->counters().rejected, 2u);
}

TEST(Pipeline, LatestWinsWhenTheSolverFallsBehind) {
  Rig rig(std::make_unique<MeanSolver>(20ms));
  for (int n = 1; n <= 100; ++n) rig.send(marker_frame(n, float(n)), 0ms);
  std::this_thread::sleep_for(500ms);
  rig.pipeline->stop();
  const auto c = rig.pipeline->counters();
  EXPECT_EQ(c.frames_in, 100u);
  EXPECT_GT(c.skipped, 50u);
  EXPECT_EQ(c.frames_out + c.skipped, 100u);  // every frame is accounted for
  const auto poses = rig.receive_poses(c.frames_out, 1000ms);
  ASSERT_FALSE(poses.empty());
  EXPECT_EQ(poses.back().frame_number, 100);  // the newest frame was solved
}

// Issue 30, finding "traffic amplification": every join re-sent every skeleton to every
// subscriber (1,000 connect/disconnects gave another receiver 600 skeleton messages a second
// instead of 4-5). Joins now only bring the next broadcast forward: at most one a second in all.
TEST(Pipeline, ChurningSubscribersDoNotMultiplyEveryonesSkeletons) {
  Rig rig(std::make_unique<MeanSolver>());
  rig.send(marker_frame(1, 1));
  ReceivedMessage m;
  for (const auto deadline = std::chrono::steady_clock::now() + 1s; std::chrono::steady_clock::now() < deadline;)
    (void)rig.receiver->receive(m, 10ms);  // the first pose and its skeleton are out
  int skeletons = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int churn = 0; std::chrono::steady_clock::now() - start < 2s; ++churn) {
    if (churn < 400) {  // joins (its subscription reaches the publisher), then leaves
      Subscriber churner(rig.ctx, rig.out, {"skeleton/"});
      ReceivedMessage ignored;
      (void)churner.receive(ignored, 2ms);
    }
    while (rig.receiver->receive(m, 0ms))
      if (m.topic == "skeleton/Bastian") ++skeletons;
    std::this_thread::sleep_for(5ms);
  }
  while (rig.receiver->receive(m, 50ms))
    if (m.topic == "skeleton/Bastian") ++skeletons;
  EXPECT_GE(skeletons, 1);
  EXPECT_LE(skeletons, 4) << "skeleton broadcasts per 2 s of churn";  // one a second (and one at the edge of the window)
}

TEST(Pipeline, PublishesSkeletonAndStatus) {
  Rig rig(std::make_unique<MeanSolver>());
  rig.send(marker_frame(1, 1));
  ReceivedMessage m;
  bool skeleton = false, status = false;
  const auto deadline = std::chrono::steady_clock::now() + 3s;
  while (!(skeleton && status) && std::chrono::steady_clock::now() < deadline) {
    if (!rig.receiver->receive(m, 50ms)) continue;
    if (m.topic == "skeleton/Bastian") {
      SkeletonDefinition d;
      ASSERT_EQ(decode(m.bytes(), d), DecodeError::none);
      EXPECT_EQ(d.version, skeleton_version(d));
      EXPECT_EQ(d.solver, "mean");
      skeleton = true;
    }
    if (m.topic == "status/live") {
      StatusReport s;
      ASSERT_EQ(decode(m.bytes(), s), DecodeError::none);
      EXPECT_EQ(s.solver, "mean");
      status = true;
    }
  }
  EXPECT_TRUE(skeleton);
  EXPECT_TRUE(status);
}
