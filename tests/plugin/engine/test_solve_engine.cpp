#include "usolver/plugin/solve_engine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <thread>

#include "counting_stream_solver.hpp"
#include "mean_solver.hpp"
#include "usolver/fit/actor.hpp"
#include "usolver/wire/output_profile.hpp"

using namespace usolver;
using usolver::test::MeanSolver;
using namespace std::chrono_literals;

namespace {

MarkerFrame frame(std::int64_t n, float x, const std::string& subject = "Bastian") {
  MarkerFrame f;
  f.subject = subject;
  f.frame_number = n;
  f.capture_time_ns = 1000 + static_cast<std::uint64_t>(n);
  f.names = {subject + ":A", subject + ":B"};
  f.positions_mm = {{x, 0, 0}, {x, 0, 0}};
  f.validity.assign(2, MarkerValidity::valid);
  return f;
}

EngineOptions options(OutputProfile profile = OutputProfile::raw, int lookahead = 0, int poses_queued = 256) {
  EngineOptions o;
  o.profile = profile;
  o.lookahead_frames = lookahead;
  o.poses_queued = poses_queued;
  return o;
}

}  // namespace

TEST(SolveEngine, SolvesEachFrameInOrderAndStampsIt) {
  SolveEngine engine(std::make_unique<MeanSolver>(), options());
  PoseFrame p;
  for (int n = 1; n <= 5; ++n) {
    engine.push(frame(n, 10.f * static_cast<float>(n)), 5000 + static_cast<std::uint64_t>(n));
    ASSERT_TRUE(engine.take_next(p, 2000ms)) << "frame " << n;
    EXPECT_EQ(p.subject, "Bastian");
    EXPECT_EQ(p.frame_number, n);
    EXPECT_EQ(p.capture_time_ns, 1000u + static_cast<std::uint64_t>(n));
    EXPECT_EQ(p.receive_time_ns, 5000u + static_cast<std::uint64_t>(n));
    EXPECT_FLOAT_EQ(p.joints[0].global_translation.x, 10.f * static_cast<float>(n));
  }
  EXPECT_FALSE(engine.take_next(p, 0ms));  // nothing new is a value, not an error
  const auto c = engine.counters();
  EXPECT_EQ(c.frames_in, 5u);
  EXPECT_EQ(c.poses_solved, 5u);
  EXPECT_EQ(c.skipped, 0u);
}

TEST(SolveEngine, TakeLatestGivesTheNewestAndDiscardsOnlyThatSubjectsOlderPoses) {
  SolveEngine engine(std::make_unique<MeanSolver>(), options());
  for (int n = 1; n <= 3; ++n) {
    engine.push(frame(n, static_cast<float>(n)), 1);
    engine.flush();
    engine.push(frame(n, 100.f + static_cast<float>(n), "Other"), 1);
    engine.flush();
  }
  PoseFrame p;
  ASSERT_TRUE(engine.take_latest("Bastian", p));
  EXPECT_EQ(p.frame_number, 3);
  EXPECT_FALSE(engine.take_latest("Bastian", p));
  for (int n = 1; n <= 3; ++n) {  // the other subject's poses are all still there, in order
    ASSERT_TRUE(engine.take_next(p, 0ms));
    EXPECT_EQ(p.subject, "Other");
    EXPECT_EQ(p.frame_number, n);
  }
}

TEST(SolveEngine, PosesNobodyTakesAreBoundedAndCounted) {
  SolveEngine engine(std::make_unique<MeanSolver>(), options(OutputProfile::raw, 0, 4));
  for (int n = 1; n <= 10; ++n) {
    engine.push(frame(n, 1.f), 1);
    engine.flush();
  }
  const auto c = engine.counters();
  EXPECT_EQ(c.poses_solved, 10u);
  EXPECT_EQ(c.poses_unread, 6u);
  PoseFrame p;
  ASSERT_TRUE(engine.take_next(p, 0ms));
  EXPECT_EQ(p.frame_number, 7);  // the oldest went first
}

TEST(SolveEngine, LatestWinsAndEveryFrameIsAccountedFor) {
  SolveEngine engine(std::make_unique<MeanSolver>(20ms), options());
  for (int n = 1; n <= 60; ++n) engine.push(frame(n, 1.f), 1);
  engine.flush();
  const auto c = engine.counters();
  EXPECT_GT(c.skipped, 0u);
  EXPECT_EQ(c.poses_solved + c.skipped, 60u);
  PoseFrame p, last;
  while (engine.take_next(p, 0ms)) last = p;
  EXPECT_EQ(last.frame_number, 60);
}

TEST(SolveEngine, LookaheadSolvesAnOlderFrameOnceItsFutureArrived) {
  SolveEngine engine(std::make_unique<MeanSolver>(), options(OutputProfile::raw, 2));
  PoseFrame p;
  engine.push(frame(1, 1.f), 1);
  engine.push(frame(2, 2.f), 2);
  engine.flush();
  EXPECT_FALSE(engine.take_next(p, 0ms));
  engine.push(frame(3, 3.f), 3);
  ASSERT_TRUE(engine.take_next(p, 2000ms));
  EXPECT_EQ(p.frame_number, 1);
  EXPECT_EQ(p.lookahead_frames, 2);
  EXPECT_EQ(p.receive_time_ns, 3u);  // when the frame that completed the window arrived
  EXPECT_FLOAT_EQ(p.joints[0].global_translation.x, 1.f);
}

TEST(SolveEngine, PosesAndSkeletonComeOutInTheOutputProfile) {
  SolveEngine engine(std::make_unique<MeanSolver>(), options(OutputProfile::unity));
  engine.push(frame(1, 1500.f), 1);
  PoseFrame p;
  ASSERT_TRUE(engine.take_next(p, 2000ms));
  EXPECT_FLOAT_EQ(p.joints[0].global_translation.z, 1.5f);  // 1500 mm forward = 1.5 m along +Z
  const auto s = engine.skeleton("Bastian");
  EXPECT_EQ(s.profile, "unity");
  EXPECT_EQ(s.length_unit, "m");
  EXPECT_EQ(s.subject, "Bastian");
  EXPECT_EQ(s.version, skeleton_version(s));
}

TEST(SolveEngine, UnknownAndBrokenMarkersAreCountedNotFatal) {
  SolveEngine engine(std::make_unique<MeanSolver>(), options());
  auto f = frame(1, 4.f);
  f.names.push_back("RBAC-1");
  f.positions_mm.push_back({9, 9, 9});
  f.validity.push_back(MarkerValidity::valid);
  f.positions_mm[1].x = std::nanf("");
  engine.push(f, 1);
  PoseFrame p;
  ASSERT_TRUE(engine.take_next(p, 2000ms));
  EXPECT_FLOAT_EQ(p.joints[0].global_translation.x, 4.f);  // the NaN marker is unobserved
  const auto c = engine.counters();
  EXPECT_EQ(c.unknown_labels, 1u);
  EXPECT_EQ(c.non_finite, 1u);
}

TEST(SolveEngine, AStreamingSolverGetsEveryFrameInOrderWithGapsFilledAndRestartsReset) {
  SolveEngine engine(std::make_unique<test::CountingStreamSolver>(), options(OutputProfile::raw, 3));
  for (int n = 1; n <= 50; ++n) engine.push(frame(n, static_cast<float>(n)), 1);  // no waiting: it queues up
  engine.push(frame(54, 54.f), 1);  // frames 51-53 never arrived
  engine.push(frame(1, 1.f), 1);    // far behind: the source restarted
  engine.flush();
  PoseFrame p;
  std::vector<std::pair<std::int64_t, float>> got;  // frame number, frames the stream had been fed
  while (engine.take_next(p, 0ms)) {
    got.emplace_back(p.frame_number, p.joints[0].global_translation.x);
    EXPECT_EQ(p.lookahead_frames, 0) << "a causal stream has no lookahead";
    EXPECT_FLOAT_EQ(p.joints[0].global_translation.y, static_cast<float>(p.frame_number)) << "the pose is its own frame's";
  }
  ASSERT_EQ(got.size(), 52u) << "every frame gets its own pose";
  for (int n = 1; n <= 50; ++n) EXPECT_EQ(got[n - 1], (std::pair<std::int64_t, float>{n, static_cast<float>(n)}));
  EXPECT_EQ(got[50], (std::pair<std::int64_t, float>{54, 54.f}));  // three missing frames fed as unobserved
  EXPECT_EQ(got[51], (std::pair<std::int64_t, float>{1, 1.f}));    // a new stream
  const auto c = engine.counters();
  EXPECT_EQ(c.skipped, 0u);
  EXPECT_EQ(c.dropped, 3u);
}

// Issue 21's first finding: two well-formed frames of one subject (-100, then INT64_MAX) used to
// overflow the gap and spin the solve thread, so no subject got another pose and flush() never
// returned. Now the jump is one source restart; the other subject keeps every pose.
TEST(SolveEngine, WildFrameNumbersOfOneSubjectNeverStallAnother) {
  constexpr auto hi = std::numeric_limits<std::int64_t>::max(), lo = std::numeric_limits<std::int64_t>::min();
  for (const bool streaming : {true, false}) {
    SCOPED_TRACE(streaming ? "streaming solver" : "window solver");
    std::unique_ptr<PoseSolver> solver;
    if (streaming) solver = std::make_unique<test::CountingStreamSolver>();
    else solver = std::make_unique<MeanSolver>();
    SolveEngine engine(std::move(solver), options());
    for (const std::int64_t n : {std::int64_t{-100}, hi, std::int64_t{1}, hi, lo}) engine.push(frame(n, 1.f, "evil"), 1);
    int others = 0;
    PoseFrame p;
    for (int n = 1; n <= 300; ++n) {
      engine.push(frame(n, 2.f, "Other"), 1);
      engine.flush();  // returns: the solve thread is not stuck
      while (engine.take_next(p, 0ms)) others += p.subject == "Other";
    }
    EXPECT_EQ(others, 300);
    const auto c = engine.counters();
    EXPECT_EQ(c.dropped, 0u) << "a jump is not 10^18 dropped frames";
    EXPECT_EQ(c.source_restarts, 4u);  // -100 -> hi, hi -> 1, 1 -> hi, hi -> lo
  }
}

// Issue 21, finding 2: every new subject costs a ring, a stream and a published skeleton, so a
// source inventing subjects once grew usolver-live to 1.7 GB. Past max_subjects, frames of new
// subjects are refused and counted; the subjects already solved keep every pose.
TEST(SolveEngine, SubjectsBeyondTheLimitAreRefusedAndCounted) {
  EngineOptions o = options();
  o.max_subjects = 2;
  SolveEngine engine(std::make_unique<test::CountingStreamSolver>(), o);
  for (int n = 1; n <= 10; ++n)
    for (const char* subject : {"A", "B", "C", "D"}) engine.push(frame(n, 1.f, subject), 1);
  engine.flush();
  PoseFrame p;
  std::map<std::string, int> poses;
  while (engine.take_next(p, 0ms)) ++poses[p.subject];
  EXPECT_EQ(poses, (std::map<std::string, int>{{"A", 10}, {"B", 10}}));
  EXPECT_EQ(engine.counters().subjects_refused, 20u);
  EXPECT_EQ(engine.counters().frames_in, 40u);
}

// A solve thread that stopped on an error is no longer invisible: the engine reports failed(), so
// the pipeline and usolver-live stop with an error instead of serving nothing.
TEST(SolveEngine, ADeadSolveThreadIsReported) {
  class OneStreamOnly final : public test::OneJointSolver {
   public:
    OneStreamOnly() : OneJointSolver("one-stream") {}
    bool solve(const MarkerWindow&, int, PoseFrame&) noexcept override { return false; }
    std::unique_ptr<SolverStream> open_stream() const override {
      if (opened_++ > 0) throw std::runtime_error("no stream for you");  // the engine's first ask is its probe
      return std::make_unique<test::CountingStream>();
    }

   private:
    mutable int opened_ = 0;
  };
  SolveEngine engine(std::make_unique<OneStreamOnly>(), options());
  EXPECT_FALSE(engine.failed());
  engine.push(frame(1, 1.f), 1);
  engine.flush();  // returns: the thread is gone
  EXPECT_TRUE(engine.failed());
}

// Issue 30, finding 4: after 16 names had each been seen once (a typo, a renamed actor, a load
// test), every new subject was refused until a restart. A subject silent for subject_timeout_s
// now gives its slot back (counted), and comes back as a new subject if it returns.
TEST(SolveEngine, SilentSubjectsGiveTheirSlotsBack) {
  EngineOptions o = options();
  o.subject_timeout_s = 0.3;
  o.poses_queued = 1024;
  SolveEngine engine(std::make_unique<test::CountingStreamSolver>(), o);
  for (int s = 0; s < o.max_subjects; ++s) engine.push(frame(1, 1.f, "typo-" + std::to_string(s)), 1);
  engine.push(frame(1, 1.f, "Bastian"), 1);  // all 16 slots taken a moment ago: refused
  engine.flush();
  EXPECT_EQ(engine.counters().subjects_refused, 1u);
  std::this_thread::sleep_for(400ms);
  for (int n = 1; n <= 600; ++n) {
    engine.push(frame(n, 1.f, "Bastian"), 1);
    if (n % 64 == 0) engine.flush();  // within the frames in flight: none skipped
  }
  engine.flush();
  PoseFrame p;
  std::map<std::string, int> poses;
  while (engine.take_next(p, 0ms)) ++poses[p.subject];
  EXPECT_EQ(poses["Bastian"], 600);
  const auto c = engine.counters();
  EXPECT_EQ(c.subjects_refused, 1u) << "the real subject was refused after the silent ones timed out";
  EXPECT_EQ(c.subjects_dropped, 16u);
  EXPECT_EQ(c.frames_in, 617u);  // the dropped ones' frames stay in the totals
}

TEST(SolveEngine, AZeroSubjectTimeoutKeepsEverySubject) {
  EngineOptions o = options();
  o.max_subjects = 1;
  o.subject_timeout_s = 0;
  SolveEngine engine(std::make_unique<test::CountingStreamSolver>(), o);
  engine.push(frame(1, 1.f, "A"), 1);
  std::this_thread::sleep_for(300ms);
  engine.push(frame(1, 1.f, "B"), 1);
  engine.flush();
  EXPECT_EQ(engine.counters().subjects_refused, 1u);
  EXPECT_EQ(engine.counters().subjects_dropped, 0u);
}

// Issue 30, finding "accounting under overload": live's own skips (frames thrown away while the
// solve thread was behind) left gaps of 32+ frames that counted as source_restarts (4-260 on a
// take that never restarts) and as dropped. They are `skipped`, and nothing else.
TEST(SolveEngine, OwnSkipsUnderOverloadAreSkippedNotDroppedOrRestarts) {
  class SlowStream final : public SolverStream {
   public:
    bool push(const float* p, const std::uint8_t* o, PoseFrame& out) noexcept override {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      return inner_.push(p, o, out);
    }
    void reset() noexcept override { inner_.reset(); }

   private:
    test::CountingStream inner_;
  };
  class SlowSolver final : public test::OneJointSolver {
   public:
    SlowSolver() : OneJointSolver("slow") {}
    bool solve(const MarkerWindow&, int, PoseFrame&) noexcept override { return false; }
    std::unique_ptr<SolverStream> open_stream() const override { return std::make_unique<SlowStream>(); }
  };
  EngineOptions o = options();
  o.frames_in_flight = 4;
  o.poses_queued = 4096;
  SolveEngine engine(std::make_unique<SlowSolver>(), o);
  for (int n = 1; n <= 2000; ++n) engine.push(frame(n, 1.f), 1);
  engine.flush();
  const auto c = engine.counters();
  EXPECT_GT(c.skipped, 100u) << "the test did not overload the engine";
  EXPECT_EQ(c.source_restarts, 0u);
  EXPECT_EQ(c.dropped, 0u);
  EXPECT_EQ(c.poses_solved + c.skipped, 2000u);
}

namespace {

// A window solver like a network: a five-joint chain whose joints are free points, each bone
// stretched differently in every frame, and rotations that are not quite the bones' directions.
class StretchySolver final : public PoseSolver {
 public:
  StretchySolver() : info_{"stretchy", "test double", "test double"} {
    skeleton_.joint_names = {"root", "a", "b", "c", "d"};
    skeleton_.parents = {-1, 0, 1, 2, 1};
    skeleton_.rest_offsets = {{0, 0, 0}, {0, 0, 300}, {0, 0, 250}, {0, 0, 200}, {150, 0, 0}};
  }
  const SolverInfo& info() const override { return info_; }
  const std::vector<std::string>& marker_slots() const override { return slots_; }
  int window_frames() const override { return 8; }
  const SkeletonDefinition& skeleton() const override { return skeleton_; }
  bool solve(const MarkerWindow& w, int target, PoseFrame& out) noexcept override {
    const float x = w.position(target, 0)[0];
    out.joints.assign(5, JointPose{});
    out.confidence.assign(5, 1.f);
    out.quality = 1.f;
    const float s = std::sin(0.37f * x);
    const float tilt = 0.1f * s;  // about X, every joint
    for (int j = 0; j < 5; ++j) {
      out.joints[j].global_rotation = {std::cos(tilt / 2), std::sin(tilt / 2), 0, 0};
      const Vec3f r = skeleton_.rest_offsets[j];
      const int P = skeleton_.parents[j];
      const Vec3f base = P < 0 ? Vec3f{x, 0, 1000} : out.joints[P].global_translation;
      const float stretch = 1 + 0.08f * std::sin(1.3f * j + x);
      out.joints[j].global_translation = {base.x + r.x * stretch + 5 * s, base.y + r.y * stretch, base.z + r.z * stretch};
    }
    return true;
  }

 private:
  SolverInfo info_;
  std::vector<std::string> slots_{"A", "B"};
  SkeletonDefinition skeleton_;
};

Vec3f rotate(const Quatf& q, const Vec3f& v) {
  // v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
  const Vec3f u{q.x, q.y, q.z};
  auto cross = [](const Vec3f& a, const Vec3f& b) { return Vec3f{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; };
  const Vec3f t = cross(u, v), c = cross(u, t);
  return {v.x + 2 * q.w * t.x + 2 * c.x, v.y + 2 * q.w * t.y + 2 * c.y, v.z + 2 * q.w * t.z + 2 * c.z};
}

// The largest distance (profile units) between a published joint and forward kinematics of the
// published local rotations on the published skeleton's rest offsets, from the root's place.
double worst_fk_miss(const PoseFrame& p, const SkeletonDefinition& s) {
  std::vector<Quatf> R(p.joints.size());
  std::vector<Vec3f> x(p.joints.size());
  double worst = 0;
  for (std::size_t j = 0; j < p.joints.size(); ++j) {
    const int P = s.parents[j];
    if (P < 0) {
      R[j] = p.joints[j].local_rotation, x[j] = p.joints[j].global_translation;
      continue;
    }
    const Quatf &a = R[P], &b = p.joints[j].local_rotation;
    R[j] = {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
    const Vec3f o = rotate(R[P], s.rest_offsets[j]);
    x[j] = {x[P].x + o.x, x[P].y + o.y, x[P].z + o.z};
    const Vec3f& g = p.joints[j].global_translation;
    worst = std::max(worst, static_cast<double>(std::hypot(g.x - x[j].x, g.y - x[j].y, g.z - x[j].z)));
  }
  return worst;
}

}  // namespace

// Issue 28, item 4: a receiver that drives a character with the local rotations on the
// skeleton it was sent must land on the positions it was sent, for every profile, and on an
// actor's bones once the subject has one.
TEST(SolveEngine, EveryPublishedPoseIsForwardKinematicsOnThePublishedSkeleton) {
  for (OutputProfile profile : {OutputProfile::raw, OutputProfile::unity}) {
    SolveEngine engine(std::make_unique<StretchySolver>(), options(profile));
    const double unit = axes_of(profile).scale;  // profile units per mm
    for (int n = 1; n <= 20; ++n) {
      engine.push(frame(n, 10.f * n), 1);
      PoseFrame p;
      ASSERT_TRUE(engine.take_next(p, 2000ms));
      EXPECT_LT(worst_fk_miss(p, engine.skeleton("Bastian")), 0.1 * unit) << to_string(profile) << " frame " << n;
    }
  }
  SolveEngine engine(std::make_unique<StretchySolver>(), options());
  engine.push(frame(1, 10.f), 1);
  PoseFrame p;
  ASSERT_TRUE(engine.take_next(p, 2000ms));
  fit::Actor actor;
  actor.joints = {"root", "a", "b", "c", "d"};
  actor.body.parents = {-1, 0, 1, 2, 1};
  actor.body.bone_mm = {{0, 0, 0}, {0, 0, 330}, {0, 0, 240}, {0, 0, 210}, {160, 0, 0}};
  engine.set_actor("Bastian", actor);
  for (int n = 2; n <= 10; ++n) {
    engine.push(frame(n, 10.f * n), 1);
    ASSERT_TRUE(engine.take_next(p, 2000ms));
  }
  const SkeletonDefinition s = engine.skeleton("Bastian");
  EXPECT_FLOAT_EQ(s.rest_offsets[1].z, 330.f);
  EXPECT_EQ(p.skeleton_version, s.version);
  EXPECT_LT(worst_fk_miss(p, s), 0.1);
  EXPECT_NEAR(p.joints[1].local_translation.z, 330.f, 0.01f);
}

namespace {

// A window solver like a network that misplaces the body: a straight three-joint chain up from
// the first marker, 30 mm off along X.
class OffsetChainSolver final : public PoseSolver {
 public:
  OffsetChainSolver() : info_{"offset-chain", "test double", "test double"} {
    skeleton_.joint_names = {"root", "a", "b"};
    skeleton_.parents = {-1, 0, 1};
    skeleton_.rest_offsets = {{0, 0, 0}, {0, 0, 300}, {0, 0, 250}};
  }
  const SolverInfo& info() const override { return info_; }
  const std::vector<std::string>& marker_slots() const override { return slots_; }
  int window_frames() const override { return 4; }
  const SkeletonDefinition& skeleton() const override { return skeleton_; }
  bool solve(const MarkerWindow& w, int target, PoseFrame& out) noexcept override {
    const float* root = w.position(target, 0);
    out.joints.assign(3, JointPose{});
    for (int j = 0; j < 3; ++j) out.joints[j].global_translation = {root[0] + 30, root[1], root[2] + (j > 0 ? 300.f : 0.f) + (j > 1 ? 250.f : 0.f)};
    return true;
  }

 private:
  SolverInfo info_;
  std::vector<std::string> slots_{"R0", "R1", "A0", "A1", "B0", "B1"};
  SkeletonDefinition skeleton_;
};

// Two markers 50 mm to either side of each joint of the chain standing at x.
MarkerFrame chain_frame(std::int64_t n, float x) {
  MarkerFrame f;
  f.subject = "Bastian";
  f.frame_number = n;
  f.capture_time_ns = 1000 + static_cast<std::uint64_t>(n);
  for (const char* j : {"R", "A", "B"})
    for (const char* side : {"0", "1"}) f.names.push_back(std::string("Bastian:") + j + side);
  for (float z : {1000.f, 1300.f, 1550.f}) f.positions_mm.insert(f.positions_mm.end(), {{x, 50, z}, {x, -50, z}});
  f.validity.assign(6, MarkerValidity::valid);
  return f;
}

}  // namespace

// Issue 28, item 5: once a subject has an actor, a network's pose is refined onto each frame's
// markers on the actor's body before it is published (as usolver-solve's default); before, and
// with refine_with_actor off, it is only made rigid where the network put it.
TEST(SolveEngine, WithAnActorANetworksPoseIsRefinedOntoTheFramesMarkers) {
  fit::Actor actor;
  actor.joints = {"root", "a", "b"};
  actor.markers = {"R0", "R1", "A0", "A1", "B0", "B1"};
  actor.body.parents = {-1, 0, 1};
  actor.body.bone_mm = {{0, 0, 0}, {0, 0, 300}, {0, 0, 250}};
  for (int j = 0; j < 3; ++j)
    for (const double side : {50.0, -50.0}) {
      actor.body.marker_joint.push_back(j);
      actor.body.marker_mm.emplace_back(0, side, 0);
      actor.body.marker_sigma_mm.push_back(fit::Vec3::Constant(10));
    }
  for (const bool refine : {true, false}) {
    EngineOptions o = options();
    o.online_calibration = false;
    o.refine_with_actor = refine;
    SolveEngine engine(std::make_unique<OffsetChainSolver>(), o);
    PoseFrame p;
    engine.push(chain_frame(1, 100), 1);
    ASSERT_TRUE(engine.take_next(p, 2000ms));
    EXPECT_NEAR(p.joints[2].global_translation.x, 130.f, 1.f);  // no actor yet: where the network put it
    engine.set_actor("Bastian", actor);
    for (int n = 2; n <= 6; ++n) {
      engine.push(chain_frame(n, 100 + n), 1);
      ASSERT_TRUE(engine.take_next(p, 2000ms));
    }
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(p.joints[j].global_translation.x, refine ? 106.f : 136.f, 1.f) << "refine " << refine << " joint " << j;
  }
}
