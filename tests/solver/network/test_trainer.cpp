#include <gtest/gtest.h>

#include <filesystem>

#include "test_paths.hpp"
#include "usolver/network/trainer.hpp"
#include "usolver/network/usolver_model.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::network;
using usolver::motion::WindowBatch;

namespace {

ModelInfo tiny_info(int frames = 8, int markers = 5, int joints = 3, int d_model = 16) {
  ModelInfo info;
  info.config = {frames, markers, joints, d_model, 2, 2, 1, 2};
  for (int m = 0; m < markers; ++m) info.markers.push_back("M" + std::to_string(m));
  for (int j = 0; j < joints; ++j) {
    info.joints.push_back("J" + std::to_string(j));
    info.parents.push_back(j - 1);
    for (float v : {0.f, 0.f, j ? 100.f : 0.f}) info.rest_offsets_mm.push_back(v);
  }
  info.skeleton_profile = "cmu-asf-23";
  info.layout = "cmu41";
  return info;
}

// A few windows of a smooth synthetic motion: markers around joints that move on circles.
WindowBatch tiny_batch(const ModelInfo& info, int size) {
  const auto& c = info.config;
  WindowBatch b;
  b.size = size, b.frames = c.frames, b.markers = c.markers, b.joints = c.joints;
  for (int w = 0; w < size; ++w)
    for (int t = 0; t < c.frames; ++t) {
      const double phase = 0.3 * w + 0.1 * t;
      for (int m = 0; m < c.markers; ++m) {
        for (double v : {1000 + 300 * std::cos(phase + m), 500 + 300 * std::sin(phase + m), 900.0 + 40 * m}) b.x.push_back(static_cast<float>(v));
        b.observed.push_back((w + t + m) % 7 != 0);
        if (!b.observed.back()) b.x[b.x.size() - 1] = b.x[b.x.size() - 2] = b.x[b.x.size() - 3] = 0.f;
      }
      for (int j = 0; j < c.joints; ++j) {
        const double a = phase * (j + 1);
        for (double v : {std::cos(a), std::sin(a), 0.0, -std::sin(a), std::cos(a), 0.0, 1000 + 200 * std::cos(phase), 500.0, 800.0 + 100 * j})
          b.y.push_back(static_cast<float>(v));
      }
    }
  b.clean = b.x;
  return b;
}

std::int64_t expected_parameters(const NetworkConfig& c) {
  const std::int64_t D = c.d_model, T = c.frames, M = c.markers, J = c.joints, F = c.ffn_factor * D;
  const std::int64_t attention = 2 * (D * 3 * D + 3 * D + D * D + D);
  const std::int64_t block = 4 * D + attention + (T * 2 * T + 2 * T + 2 * T * T + T) + (D * F + F + F * D + D) + 1;
  return 4 * D + D + M * D + T * D + 2 * c.stages * c.blocks * block + (c.stages + 1) * (M * J + J) +
         (D * 2 * D + 2 * D + 2 * D * D + D) + (D * 9 + 9);
}

}  // namespace

TEST(Trainer, ParameterCountAlphaAndGradients) {
  const ModelInfo info = tiny_info();
  Trainer t(info, TrainOptions{});
  EXPECT_EQ(t.parameter_count(), expected_parameters(info.config));
  ModelInfo paper = tiny_info(64, 41, 23, 64);
  paper.config.heads = 4;
  EXPECT_EQ(Trainer(paper, TrainOptions{}).parameter_count(), expected_parameters(paper.config));
  const auto alphas = t.alphas();
  EXPECT_EQ(alphas.size(), 4u);  // 2 stages x (encoder + decoder)
  for (double a : alphas) EXPECT_DOUBLE_EQ(a, 0.5);
  TrainOptions fast;
  fast.learning_rate = 0.5;  // drive the alpha logits hard: sigmoid keeps them in [0, 1]
  Trainer wild(info, fast);
  const auto batch = tiny_batch(info, 4);
  for (int i = 0; i < 20; ++i) wild.step(batch);
  for (double a : wild.alphas()) {
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
  }
  t.step(batch);
  EXPECT_EQ(t.parameters_without_gradient(), std::vector<std::string>{});  // gradients reach every parameter
}

// A handful of windows, overfit: the loss falls tenfold (in well under a minute on two cores).
TEST(Trainer, TinyOverfitLossFallsTenfold) {
  const ModelInfo info = tiny_info();
  TrainOptions o;
  o.learning_rate = 3e-3;
  o.epoch_windows = 4;
  o.decay_every_epochs = 1000;
  Trainer t(info, o);
  const auto batch = tiny_batch(info, 4);
  const double first = t.step(batch).total;
  double last = first;
  for (int i = 0; i < 600 && last > first / 10; ++i) last = t.step(batch).total;
  EXPECT_LT(last, first / 10) << "after " << t.steps() << " steps";
}

TEST(Trainer, LearningRateDecaysPerEpochs) {
  TrainOptions o;
  o.epoch_windows = 4;
  o.decay_every_epochs = 2;
  const ModelInfo info = tiny_info();
  Trainer t(info, o);
  const auto batch = tiny_batch(info, 4);
  EXPECT_DOUBLE_EQ(t.learning_rate(), 1e-3);
  t.step(batch);  // 4 windows: epoch 1
  EXPECT_DOUBLE_EQ(t.learning_rate(), 1e-3);
  t.step(batch);  // 8 windows: two epochs -> one decay
  EXPECT_NEAR(t.learning_rate(), 0.9e-3, 1e-12);
}

TEST(Trainer, CheckpointResumesExactly) {
  test::ScratchDir dir;
  const ModelInfo info = tiny_info();
  const auto batch = tiny_batch(info, 4);
  Trainer a(info, TrainOptions{});
  for (int i = 0; i < 3; ++i) a.step(batch);
  EXPECT_EQ(a.checkpoint_train_seconds(), 0.0);
  a.save_checkpoint(dir / "ckpt", 12.5);
  const double next_a = a.step(batch).total;
  Trainer b(info, TrainOptions{});
  b.load_checkpoint(dir / "ckpt");
  EXPECT_EQ(b.steps(), 3);
  EXPECT_EQ(b.windows_seen(), 12);
  EXPECT_EQ(b.checkpoint_train_seconds(), 12.5);  // a resumed run adds its own time to it
  EXPECT_NEAR(b.step(batch).total, next_a, 1e-6);  // same weights and Adam state
  ModelInfo other = info;
  other.config.d_model = 8;
  Trainer c(other, TrainOptions{});
  EXPECT_THROW(c.load_checkpoint(dir / "ckpt"), BadInputError);
  EXPECT_THROW(c.load_checkpoint(dir / "nothing"), BadInputError);
  TrainOptions cuda;
  cuda.device = "tpu";
  EXPECT_THROW(Trainer(info, cuda), BadInputError);
}

TEST(Trainer, AFixedSeedGivesTheSameRun) {
  const ModelInfo info = tiny_info();
  const auto batch = tiny_batch(info, 4);
  TrainOptions o;
  o.seed = 42;
  Trainer a(info, o), b(info, o);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(a.step(batch).total, b.step(batch).total) << "step " << i;
  o.seed = 43;
  Trainer c(info, o);
  EXPECT_NE(c.step(batch).total, Trainer(info, TrainOptions{}).step(batch).total);
}

// Holden's per-frame network (issue 5's learnt baseline) lives in the same module: it trains,
// every weight learns, and its file loads and solves like a U-Solver model.
TEST(Trainer, TheResnetBaselineTrainsSavesAndSolves) {
  ModelInfo info = tiny_info();
  info.config.architecture = "resnet";
  info.config.d_model = 32;
  info.config.blocks = 2;
  TrainOptions o;
  o.learning_rate = 3e-3;
  o.epoch_windows = 4;
  o.decay_every_epochs = 1000;
  Trainer t(info, o);
  const std::int64_t D = 32, M = 5, J = 3;
  EXPECT_EQ(t.parameter_count(), (4 * M * D + D) + 2 * 2 * (D * D + D) + (D * 9 * J + 9 * J));
  EXPECT_TRUE(t.alphas().empty());
  const auto batch = tiny_batch(info, 4);
  const double first = t.step(batch).total;
  EXPECT_EQ(t.parameters_without_gradient(), std::vector<std::string>{});
  double last = first;
  for (int i = 0; i < 600 && last > first / 10; ++i) last = t.step(batch).total;
  EXPECT_LT(last, first / 10) << "after " << t.steps() << " steps";

  const std::string path = (std::filesystem::temp_directory_path() / "usolver_test_resnet.safetensors").string();
  t.save_model(path, info);
  UsolverModel model = UsolverModel::load(path);
  EXPECT_EQ(model.info().config.architecture, "resnet");
  EXPECT_EQ(model.parameter_count(), t.parameter_count());
  std::vector<float> y(static_cast<std::size_t>(info.config.frames) * J * 9), expected;
  model.solve(1, batch.x.data(), batch.observed.data(), y.data());
  motion::WindowBatch one = batch;
  one.size = 1;
  t.predict(one, expected);
  ASSERT_EQ(expected.size(), y.size());
  for (std::size_t i = 0; i < y.size(); ++i) EXPECT_NEAR(y[i], expected[i], 1e-3) << i;
  std::filesystem::remove(path);
}

// The paper's Table 5 ablations: each is a network that trains, with every weight learning, and
// a file that loads back with its ablation; quaternion outputs are valid rotations.
TEST(Trainer, EveryAblationTrainsWithGradientsEverywhereAndRoundTrips) {
  const Trainer full(tiny_info(), TrainOptions{});
  for (const char* ablation : {"no-man", "tcn-man", "joint-2d", "no-temporal", "no-spatial", "quaternion"}) {
    SCOPED_TRACE(ablation);
    ModelInfo info = tiny_info();
    info.config.ablation = ablation;
    Trainer t(info, TrainOptions{});
    EXPECT_NE(t.parameter_count(), full.parameter_count());
    const auto batch = tiny_batch(info, 2);
    const double first = t.step(batch).total;
    EXPECT_EQ(t.parameters_without_gradient(), std::vector<std::string>{});
    double last = first;
    for (int i = 0; i < 30; ++i) last = t.step(batch).total;
    EXPECT_LT(last, first);
    const std::string path = (std::filesystem::temp_directory_path() / "usolver_test_ablation.safetensors").string();
    t.save_model(path, info);
    UsolverModel model = UsolverModel::load(path);
    EXPECT_EQ(model.info().config.ablation, ablation);
    std::vector<float> y(static_cast<std::size_t>(info.config.frames) * info.config.joints * 9);
    model.solve(1, batch.x.data(), batch.observed.data(), y.data());
    for (std::size_t j = 0; j < y.size(); j += 9) {
      const double c0 = std::hypot(y[j], y[j + 1], y[j + 2]), c1 = std::hypot(y[j + 3], y[j + 4], y[j + 5]);
      if (std::string(ablation) == "quaternion") {
        ASSERT_NEAR(c0, 1.0, 1e-4);
        ASSERT_NEAR(c1, 1.0, 1e-4);
        ASSERT_NEAR(y[j] * y[j + 3] + y[j + 1] * y[j + 4] + y[j + 2] * y[j + 5], 0.0, 1e-4);
      }
      for (int k = 0; k < 9; ++k) ASSERT_TRUE(std::isfinite(y[j + k]));
    }
    std::filesystem::remove(path);
  }
  ModelInfo bad = tiny_info();
  bad.config.ablation = "no-such";
  EXPECT_THROW(Trainer(bad, TrainOptions{}), BadInputError);
}

// Issue 19: the fast path (fused attention with its hand-written backward, the batch split
// between replicas on their own threads) gives the reference's loss and gradients on the same
// batch, window and causal models alike (the causal one has the learnt attention bias), to 1e-4
// of the largest gradient (float sums in another order).
TEST(TrainerFastPath, SameLossAndGradientsAsTheReference) {
  for (const bool causal : {false, true}) {
    SCOPED_TRACE(causal ? "causal" : "window");
    ModelInfo info = tiny_info(12, 7, 4, 16);
    info.config.causal = causal;
    info.config.lookback = 6, info.config.man_kernel = 3;
    const auto batch = tiny_batch(info, 6);
    for (const auto& [replicas, fused] : std::vector<std::pair<int, bool>>{{1, true}, {2, false}, {3, true}}) {
      SCOPED_TRACE("replicas " + std::to_string(replicas) + (fused ? ", fused attention" : ""));
      Trainer reference(info, TrainOptions{});
      TrainOptions o;
      o.replicas = replicas, o.fused_attention = fused;
      Trainer fast(info, o);
      std::vector<float> g_ref, g_fast;
      const StepLoss l_ref = reference.gradient(batch, g_ref), l_fast = fast.gradient(batch, g_fast);
      EXPECT_NEAR(l_fast.total, l_ref.total, 1e-5 * std::abs(l_ref.total));
      EXPECT_NEAR(l_fast.acc, l_ref.acc, 1e-5 * std::abs(l_ref.acc) + 1e-9);
      ASSERT_EQ(g_fast.size(), g_ref.size());
      float largest = 0, worst = 0;
      for (std::size_t k = 0; k < g_ref.size(); ++k) {
        largest = std::max(largest, std::abs(g_ref[k]));
        worst = std::max(worst, std::abs(g_fast[k] - g_ref[k]));
      }
      EXPECT_GT(largest, 0.f);
      EXPECT_LE(worst, 1e-4f * largest);
    }
  }
}

// Steps keep the replicas on the master's weights: after training, the fast and the reference
// trainer still agree (Adam's updates reach every copy through the shared storage).
TEST(TrainerFastPath, StepsStayWithTheReference) {
  const ModelInfo info = tiny_info();
  const auto batch = tiny_batch(info, 4);
  Trainer reference(info, TrainOptions{});
  TrainOptions o;
  o.replicas = 2, o.fused_attention = true;
  Trainer fast(info, o);
  StepLoss a, b;
  for (int i = 0; i < 5; ++i) a = reference.step(batch), b = fast.step(batch);
  EXPECT_NEAR(b.total, a.total, 1e-3 * a.total);
  std::vector<float> ya, yb;
  reference.predict(batch, ya);
  fast.predict(batch, yb);
  ASSERT_EQ(ya.size(), yb.size());
  for (std::size_t k = 0; k < ya.size(); ++k) ASSERT_NEAR(ya[k], yb[k], 1e-2f) << k;  // mm, after 5 steps
  TrainOptions none;
  none.replicas = 0;
  EXPECT_THROW(Trainer(info, none), BadInputError);
}
