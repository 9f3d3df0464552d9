#include "usolver/plugin/plugin_engine.hpp"

#include <gtest/gtest.h>

#include "test_paths.hpp"
#include "usolver/replay/c3d_marker_frame.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace std::chrono_literals;

namespace {

// Frame `t` of the bundled real capture as a capture system would send it.
MarkerFrame capture_frame(const C3dTake& c3d, std::int64_t t, const std::string& subject) {
  MarkerFrame f;
  fill_marker_frame(c3d, t, f);
  f.subject = subject;
  f.capture_time_ns = 1'700'000'000'000'000'000ull + static_cast<std::uint64_t>(t);
  return f;
}

PluginEngineOptions cluster(const std::string& profile) {
  PluginEngineOptions o;
  o.solver = "cluster";
  o.output_profile = profile;
  return o;
}

}  // namespace

TEST(PluginEngine, SolvesARealCaptureThroughTheCAbiKeepingStampsAndTimecode) {
  const auto c3d = read_c3d((test::source_dir() / "replay/data/cmu_01_01.c3d").string());
  PluginEngine engine(cluster("unreal"));
  EXPECT_EQ(engine.info().solver, "cluster");
  const auto skeleton = engine.skeleton("cmu");
  EXPECT_EQ(skeleton.profile, "unreal");
  EXPECT_EQ(skeleton.version, skeleton_version(skeleton));
  const auto frame = capture_frame(c3d, 100, "cmu");
  engine.push(frame, 42);
  PoseFrame pose;
  ASSERT_TRUE(engine.take_next(pose, 2000ms));
  EXPECT_EQ(pose.subject, "cmu");
  EXPECT_EQ(pose.frame_number, frame.frame_number);
  EXPECT_EQ(pose.capture_time_ns, frame.capture_time_ns);
  EXPECT_EQ(pose.receive_time_ns, 42u);
  ASSERT_TRUE(pose.timecode && frame.timecode);
  EXPECT_EQ(pose.timecode->frames, frame.timecode->frames);
  EXPECT_EQ(pose.timecode->subframe, frame.timecode->subframe);
  ASSERT_EQ(pose.joints.size(), skeleton.joint_names.size());
  const float root_height_cm = pose.joints[0].global_translation.z;
  EXPECT_GT(root_height_cm, 60.f);  // the subject's pelvis, in cm
  EXPECT_LT(root_height_cm, 130.f);
  EXPECT_FALSE(engine.take_next(pose, 0ms));
}

TEST(PluginEngine, AFrameTheCAbiRefusesIsCountedAndTheEngineGoesOn) {
  const auto c3d = read_c3d((test::source_dir() / "replay/data/cmu_01_01.c3d").string());
  PluginEngine engine(cluster("raw"));
  engine.push(capture_frame(c3d, 0, std::string(100, 'x')), 1);  // longer than USOLVER_SUBJECT_CAPACITY
  engine.push(capture_frame(c3d, 1, "cmu"), 1);
  PoseFrame pose;
  ASSERT_TRUE(engine.take_next(pose, 2000ms));
  EXPECT_EQ(pose.subject, "cmu");
  EXPECT_EQ(engine.counters().rejected, 1u);
  EXPECT_EQ(engine.counters().frames_in, 1u);
}

TEST(PluginEngine, BadModelsAndProfilesAreReportedAtCreation) {
  PluginEngineOptions o;
  o.model_path = (test::source_dir() / "README.md").string();
  EXPECT_THROW(PluginEngine{o}, BadInputError);
  EXPECT_THROW(PluginEngine{cluster("blender")}, std::invalid_argument);
}
