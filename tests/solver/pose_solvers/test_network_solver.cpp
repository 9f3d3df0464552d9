#include "usolver/solver/network_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "test_paths.hpp"
#include "tiny_model_info.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/network/trainer.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/fit/actor.hpp"
#include "usolver/motion/marker_layout.hpp"

using namespace usolver;

namespace {

std::string write_model(const test::ScratchDir& dir, bool causal) {
  const std::string path = dir / (causal ? "causal.safetensors" : "window.safetensors");
  const auto info = test::tiny_model_info(8, causal);
  network::Trainer(info, network::TrainOptions{}).save_model(path, info);
  return path;
}

}  // namespace

TEST(NetworkSolver, AWindowModelSolvesWindowsAndACausalOneStreams) {
  test::ScratchDir dir;
  EXPECT_EQ(make_network_solver(write_model(dir, false))->open_stream(), nullptr);

  const std::string causal = write_model(dir, true);
  const auto solver = make_network_solver(causal);
  EXPECT_NE(solver->info().description.find("streaming"), std::string::npos) << solver->info().description;
  const network::StreamingModel model = network::StreamingModel::load(causal);
  network::StreamState reference(model);
  auto stream = solver->open_stream();
  ASSERT_NE(stream, nullptr);
  std::vector<float> x(8 * 4 * 3), y(2 * 9);
  std::vector<std::uint8_t> observed(8 * 4, 1);
  observed[5] = 0;  // frame 1, marker B
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(200 * std::sin(0.4 * i) + 1000);
  PoseFrame pose;
  for (int t = 0; t < 8; ++t) {
    ASSERT_TRUE(stream->push(&x[t * 12], &observed[t * 4], pose));
    network::solve_next_frame(model, reference, &x[t * 12], &observed[t * 4], y.data());
    ASSERT_EQ(pose.joints.size(), 2u);
    EXPECT_FLOAT_EQ(pose.joints[1].global_translation.z, y[9 + 8]) << "frame " << t;
    EXPECT_FLOAT_EQ(pose.quality, t == 1 ? 3.f / 4.f : 1.f);
  }
  // A window solve of the same frames gives the stream's pose of the target frame.
  MarkerWindow w{8, 4, x.data(), observed.data()};
  PoseFrame from_window;
  ASSERT_TRUE(solver->solve(w, 7, from_window));
  EXPECT_FLOAT_EQ(from_window.joints[1].global_translation.z, pose.joints[1].global_translation.z);
}

// The shipped actor model's live streams take an actor (what online calibration hands them) and
// solve differently with it; the unconditioned streaming model's streams decline one.
TEST(NetworkSolver, AnActorModelsStreamTakesTheActor) {
  const std::string models = (test::source_dir() / "solver/models").string();
  const auto solver = make_network_solver(models + "/usolver-cmu41-actor.safetensors");
  const network::StreamingModel model = network::StreamingModel::load(models + "/usolver-cmu41-actor.safetensors");
  const auto& info = model.info();
  const motion::MarkerLayout layout = motion::load_marker_layout(motion::default_marker_layout_path());
  fit::Actor tall;
  tall.name = "tall", tall.skeleton = info.skeleton_profile, tall.layout = layout.name, tall.joints = info.joints, tall.markers = info.markers;
  tall.body = fit::template_body(info.joints, info.parents, info.rest_offsets_mm, layout);
  for (auto& b : tall.body.bone_mm) b *= 1.15;
  for (auto& m : tall.body.marker_mm) m.x() += 20;

  // A standing body's markers: the template's at rest, 1 m into the volume.
  const fit::KinematicBody rest = fit::template_body(info.joints, info.parents, info.rest_offsets_mm, layout);
  std::vector<fit::Vec3> joint(rest.joints());
  for (int j = 0; j < rest.joints(); ++j) joint[j] = (j ? joint[rest.parents[j]] : fit::Vec3(1000, 0, 900)) + rest.bone_mm[j];
  std::vector<float> x;
  for (int m = 0; m < rest.markers(); ++m)
    for (int k = 0; k < 3; ++k) x.push_back(static_cast<float>((joint[rest.marker_joint[m]] + rest.marker_mm[m])[k]));
  const std::vector<std::uint8_t> observed(rest.markers(), 1);

  auto plain = solver->open_stream(), told = solver->open_stream();
  EXPECT_TRUE(told->use_actor(tall));
  PoseFrame a, b;
  for (int t = 0; t < 10; ++t) {
    plain->push(x.data(), observed.data(), a);
    told->push(x.data(), observed.data(), b);
  }
  double moved = 0;
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    const auto &p = a.joints[j].global_translation, &q = b.joints[j].global_translation;
    moved += std::sqrt(std::pow(p.x - q.x, 2) + std::pow(p.y - q.y, 2) + std::pow(p.z - q.z, 2)) / a.joints.size();
  }
  EXPECT_GT(moved, 0.5) << "mm per joint between the template and a 15 % taller actor";  // float noise: 1e-4
  fit::Actor foreign = tall;
  foreign.joints.pop_back();
  EXPECT_THROW(told->use_actor(foreign), BadInputError);

  EXPECT_FALSE(make_network_solver(models + "/usolver-cmu41-stream.safetensors")->open_stream()->use_actor(tall));
}

// usolver-live --solver usolver-actor (issue 29 item 4): the shipped actor model by default, and
// any model not conditioned on the actor refused by name.
TEST(NetworkSolver, TheActorSolverRunsOnlyAnActorModel) {
  const std::string models = (test::source_dir() / "solver/models").string();
  EXPECT_NE(make_actor_network_solver(default_actor_model_path())->open_stream(), nullptr);
  try {
    make_actor_network_solver(models + "/usolver-cmu41-stream.safetensors");
    ADD_FAILURE() << "the unconditioned streaming model was taken";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("usolver-cmu41-stream.safetensors: not conditioned on the actor"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_actor_network_solver(models + "/usolver-cmu41.safetensors"), BadInputError);  // a window model
}

// Issue 29 item 4: a window model given a window of another size says so (rate-limited), and the
// solve fails, instead of a bare false.
TEST(NetworkSolver, AWindowOfTheWrongSizeIsRefusedWithAnError) {
  test::ScratchDir dir;
  const auto solver = make_network_solver(write_model(dir, false));
  std::vector<float> x(4 * 4 * 3, 100.f);
  std::vector<std::uint8_t> observed(4 * 4, 1);
  MarkerWindow w{4, 4, x.data(), observed.data()};  // the model takes 8 frames
  PoseFrame pose;
  testing::internal::CaptureStdout();  // spdlog's console logger
  EXPECT_FALSE(solver->solve(w, 3, pose));
  const std::string err = testing::internal::GetCapturedStdout();
  EXPECT_NE(err.find("window solver: refused a window of 4 frames x 4 markers, target 3"), std::string::npos) << err;
  EXPECT_NE(err.find("takes 8 x 4"), std::string::npos) << err;
}
