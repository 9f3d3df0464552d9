// The actor model (NetworkConfig::actor): its actor input is wired, trained, saved and streamed.
#include <gtest/gtest.h>

#include <cmath>

#include "test_paths.hpp"
#include "tiny_model_info.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/network/actor_input.hpp"
#include "usolver/network/model_metadata.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/network/streaming_model.hpp"
#include "usolver/network/trainer.hpp"
#include "usolver/network/usolver_model.hpp"

using namespace usolver;
using namespace usolver::network;

namespace {

constexpr int T = 12, M = 4, J = 2;

ModelInfo actor_info(bool actor = true) {
  ModelInfo info = test::tiny_model_info(T, /*causal=*/true);
  info.config.actor = actor;
  if (actor) info.actor_marker_offsets_mm = {0, 50, 0, 0, -50, 0, 80, 0, 100, -80, 0, 100};
  return info;
}

// Windows of two actors whose markers are the same: actor 1's head bone is 150 mm longer and its
// head markers sit 150 mm lower on it. Only the actor told can say where the head joint is.
motion::WindowBatch actor_batch(int size) {
  motion::WindowBatch b;
  b.size = size, b.frames = T, b.markers = M, b.joints = J;
  for (int w = 0; w < size; ++w) {
    const float head = w % 2 ? 550.f : 400.f, up = w % 2 ? -50.f : 100.f;
    const float offset[4][3] = {{0, 60, 0}, {0, -60, 0}, {80, 0, up}, {-80, 0, up}};
    for (int t = 0; t < T; ++t) {
      const float x0 = 100.f * (w / 2) + 15.f * t;
      const float joint[2][3] = {{x0, 0, 900}, {x0, 0, 900 + head}};
      for (int m = 0; m < M; ++m) {
        for (int a = 0; a < 3; ++a) b.x.push_back(joint[m < 2 ? 0 : 1][a] + offset[m][a]);
        b.observed.push_back(1);
      }
      for (int j = 0; j < J; ++j)
        for (float v : {1.f, 0.f, 0.f, 0.f, 1.f, 0.f, joint[j][0], joint[j][1], joint[j][2]}) b.y.push_back(v);
    }
    for (const auto& o : offset)
      for (float v : o) b.actor_marker_mm.push_back(v);
    for (float v : {0.f, 0.f, 0.f, 0.f, 0.f, head}) b.actor_bone_mm.push_back(v);
  }
  b.clean = b.x;
  return b;
}

std::int64_t count(Trainer& t) { return t.parameter_count(); }

ActorOffsets offsets_of(const motion::WindowBatch& b, int w) {
  return {{b.actor_marker_mm.begin() + w * M * 3, b.actor_marker_mm.begin() + (w + 1) * M * 3},
          {b.actor_bone_mm.begin() + w * J * 3, b.actor_bone_mm.begin() + (w + 1) * J * 3}};
}

}  // namespace

TEST(ActorModel, ParametersAreTheUnconditionedModelsPlusTwoMlps) {
  Trainer plain(actor_info(false), TrainOptions{});
  Trainer actor(actor_info(), TrainOptions{});
  const std::int64_t D = 8, mlp = 3 * D + D + D * D + D;
  EXPECT_EQ(count(actor), count(plain) + 2 * mlp);
}

TEST(ActorModel, FeaturesAreTheActorLessTheTemplateIn100Mm) {
  const ModelInfo info = actor_info();
  std::vector<float> markers(M * 3), bones(J * 3);
  actor_features(info, template_actor(info), markers.data(), bones.data());
  for (float v : markers) EXPECT_EQ(v, 0.f);
  for (float v : bones) EXPECT_EQ(v, 0.f);
  ActorOffsets a = template_actor(info);
  a.marker_mm[1] += 25;
  a.bone_mm[5] += 150;
  a.bone_mm[0] = 7;  // the root's "bone" is no input
  actor_features(info, a, markers.data(), bones.data());
  EXPECT_FLOAT_EQ(markers[1], 0.25f);
  EXPECT_FLOAT_EQ(bones[5], 1.5f);
  EXPECT_EQ(bones[0], 0.f);
  a.marker_mm.pop_back();
  EXPECT_THROW(actor_features(info, a, markers.data(), bones.data()), BadInputError);
  a = template_actor(info);
  a.bone_mm[4] = std::nanf("");
  EXPECT_THROW(actor_features(info, a, markers.data(), bones.data()), BadInputError);
  EXPECT_THROW(template_actor(actor_info(false)), BadInputError);
}

// Warm-started from an unconditioned model, the actor model starts as that model: its actor
// MLPs' last layers start at zero, whatever the actor.
TEST(ActorModel, StartsAsTheModelItWarmStartsFrom) {
  test::ScratchDir dir;
  const auto batch = actor_batch(2);
  {
    TrainOptions o;
    o.learning_rate = 1e-2;
    Trainer plain(actor_info(false), o);
    for (int i = 0; i < 3; ++i) plain.step(batch);
    plain.save_model(dir / "plain.safetensors", actor_info(false));
  }
  Trainer actor(actor_info(), TrainOptions{});
  EXPECT_EQ(actor.initialise_from(dir / "plain.safetensors").size(), 8u);  // 2 MLPs x 2 layers x (weight, bias)
  actor.save_model(dir / "actor.safetensors", actor_info());
  UsolverModel p = UsolverModel::load(dir / "plain.safetensors"), a = UsolverModel::load(dir / "actor.safetensors");
  std::vector<float> yp(T * J * 9), ya(T * J * 9);
  p.solve(1, batch.x.data(), batch.observed.data(), yp.data());
  const ActorOffsets other = offsets_of(batch, 1);
  a.solve(1, batch.x.data(), batch.observed.data(), ya.data(), &other);
  for (std::size_t i = 0; i < yp.size(); ++i) EXPECT_NEAR(ya[i], yp[i], 1e-3);
}

// Two actors the markers cannot tell apart: told the actor, the model fits both, and telling it
// the other actor moves the head joint by most of the 150 mm between them (a model blind to the
// actor cannot do better than halfway between the two).
TEST(ActorModel, TrainsOnTheActorAndTheActorChangesTheOutput) {
  const ModelInfo info = actor_info();
  TrainOptions o;
  o.learning_rate = 3e-3;
  o.epoch_windows = 4;
  o.decay_every_epochs = 1000;
  Trainer t(info, o);
  const auto batch = actor_batch(4);
  const double first = t.step(batch).total;
  double last = first;
  for (int i = 0; i < 600; ++i) last = t.step(batch).total;
  EXPECT_LT(last, first / 10);
  EXPECT_TRUE(t.parameters_without_gradient().empty());

  test::ScratchDir dir;
  t.save_model(dir / "actor.safetensors", info);
  UsolverModel model = UsolverModel::load(dir / "actor.safetensors");
  const auto one = actor_batch(2);  // window 0: actor 0; window 1: actor 1
  const ActorOffsets told[2] = {offsets_of(one, 0), offsets_of(one, 1)};
  ASSERT_EQ(std::vector<float>(one.x.begin(), one.x.begin() + T * M * 3), std::vector<float>(one.x.begin() + T * M * 3, one.x.end()));
  std::vector<float> as0(T * J * 9), as1(T * J * 9);
  model.solve(1, one.x.data(), one.observed.data(), as0.data(), &told[0]);
  model.solve(1, one.x.data(), one.observed.data(), as1.data(), &told[1]);
  double moved = 0;
  for (int f = 0; f < T; ++f) moved += (as1[(f * J + 1) * 9 + 8] - as0[(f * J + 1) * 9 + 8]) / T;
  EXPECT_GT(moved, 100.0) << "mm of head height between being told actor 1 and actor 0 (truth: 150)";
}

// The file carries the conditioning (config and template), and the Eigen stream solves an actor
// as the LibTorch network does.
TEST(ActorModel, FileRoundTripAndStreamWithAnActor) {
  test::ScratchDir dir;
  const ModelInfo info = actor_info();
  TrainOptions o;
  o.learning_rate = 1e-2;
  Trainer t(info, o);
  const auto batch = actor_batch(2);
  for (int i = 0; i < 5; ++i) t.step(batch);
  t.save_model(dir / "actor.safetensors", info);
  const ModelInfo back = read_model_info(dir / "actor.safetensors", read_safetensors(dir / "actor.safetensors"));
  EXPECT_TRUE(back.config.actor);
  EXPECT_EQ(back.actor_marker_offsets_mm, info.actor_marker_offsets_mm);

  UsolverModel whole = UsolverModel::load(dir / "actor.safetensors");
  const StreamingModel stream = StreamingModel::load(dir / "actor.safetensors");
  const ActorOffsets actor = offsets_of(batch, 1);
  std::vector<float> expected(T * J * 9), templ(T * J * 9), got(J * 9);
  whole.solve(1, batch.x.data(), batch.observed.data(), expected.data(), &actor);
  whole.solve(1, batch.x.data(), batch.observed.data(), templ.data());
  StreamState state(stream);
  set_stream_actor(stream, state, actor);
  for (int f = 0; f < T; ++f) {
    solve_next_frame(stream, state, &batch.x[f * M * 3], &batch.observed[f * M], got.data());
    for (int i = 0; i < J * 9; ++i) EXPECT_NEAR(got[i], expected[f * J * 9 + i], i % 9 >= 6 ? 1e-2 : 1e-4) << "frame " << f;
  }
  StreamState fresh(stream);  // a new stream is on the template until told
  solve_next_frame(stream, fresh, batch.x.data(), batch.observed.data(), got.data());
  for (int i = 0; i < J * 9; ++i) EXPECT_NEAR(got[i], templ[i], i % 9 >= 6 ? 1e-2 : 1e-4);
  ActorOffsets wrong = actor;
  wrong.bone_mm.resize(3);
  EXPECT_THROW(set_stream_actor(stream, state, wrong), BadInputError);

  // A model file whose config says actor but whose template is missing is refused, by name.
  TensorFile f = read_safetensors(dir / "actor.safetensors");
  f.metadata.erase("actor_marker_offsets_mm");
  write_safetensors(dir / "broken.safetensors", f);
  try {
    UsolverModel::load(dir / "broken.safetensors");
    FAIL() << "loaded a model without its actor template";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("actor_marker_offsets_mm"), std::string::npos) << e.what();
  }
}
