#include <gtest/gtest.h>

#include <sched.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "toy_body.hpp"
#include "usolver/plugin/online_calibration.hpp"

using namespace usolver;
using namespace std::chrono_literals;

namespace {

struct Toy {
  fit::KinematicBody templ = toy::body(), actor = toy::body();
  std::vector<std::string> joints;
  motion::MarkerLayout layout;
  Toy() {
    for (int j = 1; j < actor.joints(); ++j) actor.bone_mm[j] *= 1.06;
    for (int j = 0; j < templ.joints(); ++j) joints.push_back("j" + std::to_string(j));
    layout.name = "toy28";
    for (int m = 0; m < templ.markers(); ++m) layout.markers.push_back({"M" + std::to_string(m), joints[templ.marker_joint[m]], motion::Vec3::Zero(), motion::Vec3::Constant(10), "", -1});
  }
  // Frames [from, to) of the actor's motion at 100 Hz of stream time.
  void feed(OnlineCalibration& c, const std::string& subject, int from, int to) const {
    const std::vector<std::uint8_t> seen(static_cast<std::size_t>(actor.markers()), 1);
    for (int t = from; t < to; ++t)
      c.offer(subject, static_cast<std::uint64_t>(t) * 10'000'000, toy::markers(actor, toy::pose(actor, t)).data(), seen.data());
  }
};

// `pose` (the solver's raw PoseFrame: global rotations and positions, mm) of the toy pose `p`,
// every joint moved `off_x_mm` along X.
void set_pose(PoseFrame& pose, const toy::Pose& p, double off_x_mm = 0) {
  for (std::size_t j = 0; j < pose.joints.size(); ++j) {
    const motion::Quat q(p.R_WJ[j]);
    const motion::Vec3 at = p.p_WJ[j] + motion::Vec3(off_x_mm, 0, 0);
    pose.joints[j].global_rotation = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
    pose.joints[j].global_translation = {static_cast<float>(at.x()), static_cast<float>(at.y()), static_cast<float>(at.z())};
  }
}

std::optional<fit::Actor> wait_for(OnlineCalibration& c, const std::string& subject) {
  for (int i = 0; i < 300; ++i) {
    if (auto a = c.take(subject)) return a;
    std::this_thread::sleep_for(50ms);
  }
  return std::nullopt;
}

// Each thread of this process by id: its nice value and scheduling policy (/proc/self/task/*/stat,
// fields 19 and 41).
std::map<std::string, std::pair<int, int>> nice_and_policy_of_threads() {
  std::map<std::string, std::pair<int, int>> out;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "stat");
    const std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::istringstream fields(stat.substr(stat.rfind(')') + 2));  // from field 3, the state
    const std::vector<std::string> f((std::istream_iterator<std::string>(fields)), std::istream_iterator<std::string>());
    if (f.size() > 38) out[task.path().filename().string()] = {std::stoi(f[16]), std::stoi(f[38])};
  }
  return out;
}

}  // namespace

// Background work with a guaranteed share of a saturated machine: nice 5 under the ordinary
// policy (nice 19 starved it beside two busy processes; SCHED_IDLE's share is a fifth of that).
TEST(OnlineCalibration, TheWorkerRunsAtNice5UnderTheOrdinaryPolicy) {
  const Toy toy;
  const auto before = nice_and_policy_of_threads();
  OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, {});
  std::pair<int, int> worker{-100, -1};
  for (int i = 0; i < 100 && worker.first != 5; ++i) {  // the worker lowers itself as it starts
    for (const auto& [tid, t] : nice_and_policy_of_threads())
      if (!before.count(tid)) worker = t;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(worker.first, 5);
  EXPECT_EQ(worker.second, SCHED_OTHER);
}

// usolver-live --calibration-nice: another share, asked for.
TEST(OnlineCalibration, TheWorkerRunsAtTheNiceValueAskedFor) {
  const Toy toy;
  const auto before = nice_and_policy_of_threads();
  OnlineCalibrationOptions o;
  o.nice = 10;
  OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, o);
  int worker = -100;
  for (int i = 0; i < 100 && worker != 10; ++i) {
    for (const auto& [tid, t] : nice_and_policy_of_threads())
      if (!before.count(tid)) worker = t.first;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(worker, 10);
}

TEST(OnlineCalibration, AFirstEstimateAfterTheFirstSecondsThenRefinements) {
  const Toy toy;
  OnlineCalibrationOptions o;
  o.first_s = 2, o.every_s = 2;
  OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, o);
  toy.feed(c, "A", 0, 150);  // 1.5 s: not yet
  std::this_thread::sleep_for(300ms);
  EXPECT_FALSE(c.take("A"));
  EXPECT_EQ(c.state("A").state, SubjectCalibration::State::collecting);
  toy.feed(c, "A", 150, 250);
  const auto first = wait_for(c, "A");
  ASSERT_TRUE(first);
  EXPECT_EQ(first->name, "A");
  // The bones it found are the actor's (6 % longer than the template's), to a few mm.
  for (int j = 1; j < toy.actor.joints(); ++j) EXPECT_LT((first->body.bone_mm[j] - toy.actor.bone_mm[j]).norm(), 5.0) << j;
  const SubjectCalibration s = c.state("A");
  EXPECT_EQ(s.state, SubjectCalibration::State::calibrated);
  EXPECT_EQ(s.updates, 1u);
  EXPECT_LT(s.rms_mm, 2.0f);
  toy.feed(c, "A", 250, 500);
  ASSERT_TRUE(wait_for(c, "A"));  // refined on everything kept
  EXPECT_GE(c.state("A").updates, 2u);
  EXPECT_EQ(c.state("B").state, SubjectCalibration::State::none);  // never seen
}

TEST(OnlineCalibration, FrozenAndGivenSubjectsAreLeftAlone) {
  const Toy toy;
  OnlineCalibrationOptions o;
  o.first_s = 1, o.every_s = 1, o.freeze_after_s = 1.5;
  OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, o);
  toy.feed(c, "A", 0, 400);
  // The first calibration on 1.5 s of stream or more freezes it (one on less is still refined).
  for (int i = 0; i < 300 && c.state("A").state != SubjectCalibration::State::frozen; ++i) std::this_thread::sleep_for(50ms);
  ASSERT_EQ(c.state("A").state, SubjectCalibration::State::frozen);
  const auto updates = c.state("A").updates;
  toy.feed(c, "A", 400, 700);
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(c.state("A").updates, updates);  // frozen: no more calibrations

  c.give("G");
  toy.feed(c, "G", 0, 300);
  std::this_thread::sleep_for(500ms);
  EXPECT_FALSE(c.take("G"));
  EXPECT_EQ(c.state("G").state, SubjectCalibration::State::given);
  EXPECT_FALSE(c.freeze("nobody"));
}

TEST(OnlineCalibration, KeepsABoundedRingOfFramesAndCalibratesOnThemInStreamOrder) {
  const Toy toy;
  OnlineCalibrationOptions o;
  o.first_s = 3, o.sample_hz = 100, o.max_frames = 80;  // 4 s kept at 100 Hz: the ring wraps four times
  OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, o);
  toy.feed(c, "A", 0, 400);
  const auto actor = wait_for(c, "A");
  ASSERT_TRUE(actor);
  for (int j = 1; j < toy.actor.joints(); ++j) EXPECT_LT((actor->body.bone_mm[j] - toy.actor.bone_mm[j]).norm(), 5.0) << j;
  EXPECT_LT(c.state("A").rms_mm, 2.0f);
}

// Issue 30, finding "garbage calibrated": a subject of random markers was published as calibrated
// at RMS 2,200 mm. It now stays without an actor, `rejected`, with the reason.
TEST(OnlineCalibration, RandomMarkersAreRejectedWithTheReasonAndNoActor) {
  const Toy toy;
  OnlineCalibrationOptions o;
  o.first_s = 1, o.every_s = 1;
  OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, o);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> in_volume(-700.f, 700.f);
  std::vector<float> xyz(static_cast<std::size_t>(toy.templ.markers()) * 3);
  const std::vector<std::uint8_t> seen(static_cast<std::size_t>(toy.templ.markers()), 1);
  for (int t = 0; t < 200; ++t) {
    for (auto& v : xyz) v = 1000.f + in_volume(rng);
    c.offer("noise", static_cast<std::uint64_t>(t) * 10'000'000, xyz.data(), seen.data());
  }
  for (int i = 0; i < 300 && c.state("noise").state != SubjectCalibration::State::rejected; ++i) std::this_thread::sleep_for(20ms);
  EXPECT_EQ(c.state("noise").state, SubjectCalibration::State::rejected);
  EXPECT_NE(c.state("noise").reason.find("median marker residual"), std::string::npos) << c.state("noise").reason;
  EXPECT_FALSE(c.take("noise"));
}

// After a source restart the next refit ran on 5-7 frames; it now waits for first_s of the new stream.
TEST(OnlineCalibration, ARefitAfterARestartWaitsForEnoughNewFrames) {
  const Toy toy;
  OnlineCalibrationOptions o;
  o.first_s = 1, o.every_s = 1;
  OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, o);
  toy.feed(c, "A", 0, 150);
  ASSERT_TRUE(wait_for(c, "A"));
  const auto updates = c.state("A").updates;
  c.restart("A");
  toy.feed(c, "A", 1000, 1030);  // 0.3 s of the new stream
  std::this_thread::sleep_for(600ms);
  EXPECT_FALSE(c.take("A")) << "refitted on a handful of frames after the restart";
  EXPECT_EQ(c.state("A").updates, updates);
  toy.feed(c, "A", 1030, 1150);
  EXPECT_TRUE(wait_for(c, "A"));
}

// Issue 28 item 6: a new actor is published only when it explains the newest frames (held back
// from its calibration) better than the current one. A stretch of another body's markers (a
// marker set moved, a wrong subject name) drags the refit off; the actor already published, which
// explains the newest frames better, stays, and Status says why.
TEST(OnlineCalibration, ARefitThatExplainsTheNewestFramesWorseIsNotPublished) {
  Toy toy;
  OnlineCalibrationOptions o;
  o.first_s = 2, o.every_s = 4;
  OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, o);
  toy.feed(c, "A", 0, 250);
  ASSERT_TRUE(wait_for(c, "A"));
  EXPECT_EQ(c.state("A").updates, 1u);
  Toy other = toy;
  for (int j = 1; j < other.actor.joints(); ++j) other.actor.bone_mm[j] *= 1.25;
  other.feed(c, "A", 250, 450);
  toy.feed(c, "A", 450, 800);
  for (int i = 0; i < 300 && c.state("A").reason.empty() && !c.take("A"); ++i) std::this_thread::sleep_for(20ms);
  EXPECT_EQ(c.state("A").updates, 1u) << "a refit dragged off by another body's markers was published";
  EXPECT_NE(c.state("A").reason.find("explains the newest"), std::string::npos) << c.state("A").reason;
  EXPECT_EQ(c.state("A").state, SubjectCalibration::State::calibrated);  // the current actor stays
}

// The solver's own poses guide the calibration (OnlineCalibration::guide): the joints of the
// frames it kept are points each joint passes through. The actor's own joints leave a moving
// stream's calibration as the markers alone give it; joints placed 40 mm off pull the markers
// after them, so the refit explains the held-back frames worse and the gate refuses it.
TEST(OnlineCalibration, TheSolversPosesOfTheKeptFramesGuideTheCalibration) {
  Toy toy;
  toy.actor = toy.templ;  // the guides are made rigid on the template's bones (fit::guide_joints_of_poses): here the actor's
  OnlineCalibrationOptions o;
  o.first_s = 2;
  const std::vector<std::uint8_t> seen(static_cast<std::size_t>(toy.actor.markers()), 1);
  PoseFrame pose;  // the solver's raw pose: global rotations and positions, mm
  pose.joints.resize(static_cast<std::size_t>(toy.actor.joints()));
  std::vector<std::optional<fit::Actor>> actors;
  std::string refused;
  for (int guide : {0, 1, 2}) {  // none, the actor's joints, joints 40 mm off
    OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, o);
    for (int t = 0; t < 250; ++t) {
      const std::uint64_t t_ns = static_cast<std::uint64_t>(t) * 10'000'000;
      const toy::Pose p = toy::pose(toy.actor, t);
      c.offer("A", t_ns, toy::markers(toy.actor, p).data(), seen.data());
      set_pose(pose, p, guide == 2 ? 40 : 0);
      if (guide) c.guide("A", t_ns, pose);
    }
    c.guide("A", 1, pose);                               // no frame kept at that time: ignored
    c.guide("A", 2'490'000'000, PoseFrame{});             // a pose of another size: ignored
    if (guide < 2) {
      actors.push_back(wait_for(c, "A"));
      ASSERT_TRUE(actors.back()) << "guide " << guide << ": " << c.state("A").reason;
      continue;
    }
    for (int i = 0; i < 300 && c.state("A").reason.empty(); ++i) std::this_thread::sleep_for(50ms);
    refused = c.state("A").reason;
    EXPECT_FALSE(c.take("A"));
  }
  double moved = 0;  // the mean marker offset change from the markers-only actor, mm
  for (int m = 0; m < toy.actor.markers(); ++m) moved += (actors[1]->body.marker_mm[m] - actors[0]->body.marker_mm[m]).norm();
  EXPECT_LT(moved / toy.actor.markers(), 2.0);
  EXPECT_NE(refused.find("explains the newest"), std::string::npos) << refused;
}

// The skeletons' proportions (OnlineCalibrationOptions::proportions) give the bones a guided
// calibration starts from and the guides are made rigid on: predicted from the limb lengths of the
// solver's poses. Guided by the actor's own joints, an actor 6 % longer than the template comes
// out on its own bones with proportions that predict them; on the template's it is pulled back.
TEST(OnlineCalibration, TheProportionsGiveTheGuidedCalibrationsBones) {
  Toy toy;
  fit::ProportionModel predicts_the_actor;  // one limb (the thigh, joint 4's bone): every bone the actor's
  predicts_the_actor.limbs = {{4, 4}};
  predicts_the_actor.mean_lengths_mm = Eigen::VectorXd::Constant(1, toy.actor.bone_mm[4].norm());
  for (int j = 0; j < toy.actor.joints(); ++j) {
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(3, 2);
    c.col(0) = toy.actor.bone_mm[j];
    predicts_the_actor.coefficients.push_back(c);
  }
  const std::vector<std::uint8_t> seen(static_cast<std::size_t>(toy.actor.markers()), 1);
  PoseFrame pose;
  pose.joints.resize(static_cast<std::size_t>(toy.actor.joints()));
  double bone_error_mm[2] = {0, 0};  // mean over bones: on the template's, then with the proportions
  for (int with : {0, 1}) {
    OnlineCalibrationOptions o;
    o.first_s = 2;
    if (with) o.proportions = predicts_the_actor;
    OnlineCalibration c(toy.templ, toy.joints, "toy-7", toy.layout, o);
    for (int t = 0; t < 250; ++t) {
      const std::uint64_t t_ns = static_cast<std::uint64_t>(t) * 10'000'000;
      const toy::Pose p = toy::pose(toy.actor, t);
      c.offer("A", t_ns, toy::markers(toy.actor, p).data(), seen.data());
      set_pose(pose, p);
      c.guide("A", t_ns, pose);
    }
    const auto actor = wait_for(c, "A");
    ASSERT_TRUE(actor) << with << ": " << c.state("A").reason;
    for (int j = 1; j < toy.actor.joints(); ++j) bone_error_mm[with] += (actor->body.bone_mm[j] - toy.actor.bone_mm[j]).norm() / (toy.actor.joints() - 1);
  }
  EXPECT_LT(bone_error_mm[1], 2.0);
  EXPECT_LT(bone_error_mm[1], 0.5 * bone_error_mm[0]) << bone_error_mm[0];  // 0.0 against 9.6 mm
}
