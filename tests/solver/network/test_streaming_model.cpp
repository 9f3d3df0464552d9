#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "test_paths.hpp"
#include "tiny_model_info.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/network/take_solver.hpp"
#include "usolver/network/trainer.hpp"
#include "usolver/network/usolver_model.hpp"
#include "malloc_counter.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::network;

namespace {

constexpr int T = 20, M = 4, J = 2;


// A walking subject's markers with gaps: marker 2 missing for frames 6-9, nothing seen at frame 12.
motion::WindowBatch stream_batch() {
  motion::WindowBatch b;
  b.size = 1, b.frames = T, b.markers = M, b.joints = J;
  b.x.resize(T * M * 3);
  b.observed.assign(T * M, 1);
  for (int t = 0; t < T; ++t)
    for (int m = 0; m < M; ++m) {
      for (int a = 0; a < 3; ++a) b.x[(t * M + m) * 3 + a] = static_cast<float>(300 * std::sin(0.9 * m + 1.7 * a) + (a == 0 ? 12.0 * t : 0.0));
      b.observed[t * M + m] = !((m == 2 && t >= 6 && t < 10) || t == 12);
    }
  b.y.resize(T * J * 9);
  for (std::size_t i = 0; i < b.y.size(); ++i) b.y[i] = static_cast<float>(std::cos(0.3 * i)) * (i % 9 >= 6 ? 400.f : 1.f);
  return b;
}

// (tiny_model_info's lookback of 5 is shorter than the stream, so the too-distant past is masked.)
// A causal model whose every weight has moved off its initialisation (the MAN's output layer and
// the attention bias start at zero), written to `path`.
void write_trained_model(const std::string& path, bool causal = true) {
  const ModelInfo info = test::tiny_model_info(T, causal);
  TrainOptions o;
  o.learning_rate = 1e-2;
  Trainer t(info, o);
  const auto b = stream_batch();
  for (int i = 0; i < 5; ++i) t.step(b);
  ASSERT_TRUE(t.parameters_without_gradient().empty());
  t.save_model(path, info);
}

std::vector<float> stream(const StreamingModel& model, StreamState& state, const motion::WindowBatch& b, int frames) {
  std::vector<float> y(static_cast<std::size_t>(frames) * J * 9);
  for (int t = 0; t < frames; ++t) solve_next_frame(model, state, &b.x[t * M * 3], &b.observed[t * M], &y[t * J * 9]);
  return y;
}

}  // namespace

TEST(StreamingModel, EqualsTheNetworkOverTheWholeStream) {
  test::ScratchDir dir;
  write_trained_model(dir / "causal.safetensors");
  UsolverModel window = UsolverModel::load(dir / "causal.safetensors");
  const StreamingModel model = StreamingModel::load(dir / "causal.safetensors");
  const auto b = stream_batch();
  std::vector<float> whole(T * J * 9);
  window.solve(1, b.x.data(), b.observed.data(), whole.data());
  StreamState state(model);
  const auto frame_by_frame = stream(model, state, b, T);
  EXPECT_EQ(state.frames_seen(), T);
  for (std::size_t i = 0; i < whole.size(); ++i)
    EXPECT_NEAR(frame_by_frame[i], whole[i], i % 9 >= 6 ? 1e-2 : 1e-4) << "frame " << i / (J * 9) << " value " << i % 9;
}

TEST(StreamingModel, AFrameAllocatesNothing) {
  test::ScratchDir dir;
  write_trained_model(dir / "causal.safetensors");
  const StreamingModel model = StreamingModel::load(dir / "causal.safetensors");
  const auto b = stream_batch();
  StreamState state(model);
  std::vector<float> y(J * 9);
  const long before = g_mallocs.load();
  for (int t = 0; t < T; ++t) solve_next_frame(model, state, &b.x[t * M * 3], &b.observed[t * M], y.data());
  state.reset();
  solve_next_frame(model, state, b.x.data(), b.observed.data(), y.data());
  EXPECT_EQ(g_mallocs.load() - before, 0);
  EXPECT_GT(g_mallocs.load(), 0) << "the counter sees allocations at all";
}

TEST(StreamingModel, EarlierFramesIgnoreLaterOnesAndResetForgets) {
  test::ScratchDir dir;
  write_trained_model(dir / "causal.safetensors");
  const StreamingModel model = StreamingModel::load(dir / "causal.safetensors");
  auto b = stream_batch();
  StreamState state(model);
  const auto first = stream(model, state, b, T);
  // The window network over a stream whose last frames changed: the earlier frames' poses stay.
  UsolverModel window = UsolverModel::load(dir / "causal.safetensors");
  for (int i = 15 * M * 3; i < T * M * 3; ++i) b.x[i] += 250.f;
  std::vector<float> changed(T * J * 9);
  window.solve(1, b.x.data(), b.observed.data(), changed.data());
  for (int i = 0; i < 15 * J * 9; ++i) EXPECT_NEAR(changed[i], first[i], 1e-2);
  EXPECT_GT(std::abs(changed[17 * J * 9 + 6] - first[17 * J * 9 + 6]), 1.f);
  // After reset() the stream starts over and repeats itself exactly.
  state.reset();
  EXPECT_EQ(state.frames_seen(), 0);
  const auto again = stream(model, state, stream_batch(), T);
  EXPECT_EQ(again, first);
}

TEST(StreamingModel, TrainingStartsFromTheTensorsAWindowModelShares) {
  test::ScratchDir dir;
  write_trained_model(dir / "window.safetensors", false);
  Trainer causal(test::tiny_model_info(T, true), TrainOptions{});
  const auto fresh = causal.initialise_from(dir / "window.safetensors");
  for (const char* name : {"step_embed.weight", "encoder.0.temporal_bias", "encoder.0.man.fc1.weight", "decoder.1.man.fc2.bias"})
    EXPECT_NE(std::find(fresh.begin(), fresh.end(), name), fresh.end()) << name;
  for (const char* name : {"embed.weight", "encoder.0.spatial.qkv.weight", "head.bias"})
    EXPECT_EQ(std::find(fresh.begin(), fresh.end(), name), fresh.end()) << name;
  std::ofstream(dir / "junk.safetensors") << "not a model";
  EXPECT_THROW(causal.initialise_from(dir / "junk.safetensors"), BadInputError);
}

TEST(StreamingModel, WindowModelsAndBrokenFilesAreRefused) {
  test::ScratchDir dir;
  write_trained_model(dir / "window.safetensors", false);
  try {
    StreamingModel::load(dir / "window.safetensors");
    FAIL() << "a window model loaded as a streaming one";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("not causal"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StreamingModel::load(dir / "none.safetensors"), BadInputError);
  // A causal model with a tensor missing, or of the wrong shape, names it.
  write_trained_model(dir / "causal.safetensors");
  auto error_of = [&](const std::string& path) -> std::string {
    try {
      StreamingModel::load(path);
    } catch (const BadInputError& e) {
      return e.what();
    }
    return "no error";
  };
  TensorFile f = read_safetensors(dir / "causal.safetensors");
  f.tensors.erase("decoder.1.man.fc1.weight");
  write_safetensors(dir / "missing.safetensors", f);
  EXPECT_NE(error_of(dir / "missing.safetensors").find("lacks tensor decoder.1.man.fc1.weight"), std::string::npos)
      << error_of(dir / "missing.safetensors");
  f = read_safetensors(dir / "causal.safetensors");
  f.tensors["encoder.0.temporal_bias"].shape = {5, 2};
  write_safetensors(dir / "shape.safetensors", f);
  EXPECT_NE(error_of(dir / "shape.safetensors").find("encoder.0.temporal_bias has the wrong shape"), std::string::npos)
      << error_of(dir / "shape.safetensors");
  f = read_safetensors(dir / "causal.safetensors");
  f.tensors["extra.weight"] = {{1}, {0.f}};
  write_safetensors(dir / "extra.safetensors", f);
  EXPECT_NE(error_of(dir / "extra.safetensors").find("a different architecture"), std::string::npos)
      << error_of(dir / "extra.safetensors");
}

TEST(StreamingModel, ATakeSolvedOnTwoThreadsEqualsOneStream) {
  test::ScratchDir dir;
  write_trained_model(dir / "causal.safetensors");
  const StreamingModel model = StreamingModel::load(dir / "causal.safetensors");
  const int F = 400;  // long enough for two stretches after the receptive field's warm-up
  ASSERT_LT(8 * model.info().config.receptive_field(), F);
  motion::MarkerTrajectories take;
  take.labels = model.info().markers;
  take.frame_count = F;
  const auto b = stream_batch();
  for (int t = 0; t < F; ++t) {
    const int src = t % T;
    for (int i = 0; i < M * 3; ++i) take.positions_mm.push_back(b.x[src * M * 3 + i] + (i % 3 == 0 ? 15.f * t : 0.f));
    for (int m = 0; m < M; ++m) take.valid.push_back(src == 12 ? 1 : b.observed[src * M + m]);  // every frame sees a marker
  }
  const auto one = solve_stream(model, take, 1), two = solve_stream(model, take, 2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_NEAR(one[i], two[i], 1e-3) << "frame " << i / (J * 9);
  // and solve_take gives the stream in both protocols for a causal model
  UsolverModel window = UsolverModel::load(dir / "causal.safetensors");
  ASSERT_NE(window.streaming(), nullptr);
  EXPECT_EQ(solve_take(window, take, Protocol::live), one);
  EXPECT_EQ(solve_take(window, take, Protocol::offline, 16, 2), two);
}
