#include "usolver/solver/network_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "test_paths.hpp"
#include "tiny_model_info.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/network/trainer.hpp"
#include "usolver/core/errors.hpp"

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
