#include "usolver/network/take_solvers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_paths.hpp"
#include "usolver/motion/marker_layout.hpp"
#include "usolver/network/network_config.hpp"
#include "usolver/fit/rigid_pose.hpp"
#include "usolver/motion/joint_values.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::network;

namespace {

std::string shipped(const std::string& file) { return (test::source_dir() / "solver/models" / file).string(); }

// F frames of 41 markers drifting along +X: not a person, but every solver solves it.
motion::MarkerTrajectories drifting_take(const std::vector<std::string>& markers, int F) {
  const int M = static_cast<int>(markers.size());
  motion::MarkerTrajectories take{markers, F, std::vector<float>(static_cast<std::size_t>(F) * M * 3),
                                  std::vector<std::uint8_t>(static_cast<std::size_t>(F) * M, 1)};
  for (int t = 0; t < F; ++t)
    for (int m = 0; m < M; ++m)
      for (int k = 0; k < 3; ++k)
        take.positions_mm[(t * M + m) * 3 + k] = static_cast<float>((k == 2 ? 1000 : 0) + 300 * std::sin(0.7 * m + 1.3 * k) + (k == 0 ? 8.0 * t : 0.0));
  return take;
}

// An actor 1.2 times the reference skeleton, with the layout model's markers.
fit::Actor tall_actor(const ModelInfo& info) {
  const motion::MarkerLayout layout = motion::load_marker_layout(motion::default_marker_layout_path());
  fit::Actor tall;
  tall.name = "tall", tall.skeleton = info.skeleton_profile, tall.layout = layout.name, tall.joints = info.joints, tall.markers = info.markers;
  tall.body = fit::template_body(info.joints, info.parents, info.rest_offsets_mm, layout);
  for (auto& b : tall.body.bone_mm) b *= 1.2;
  return tall;
}

}  // namespace

TEST(TakeSolvers, EveryNameBuildsFromItsShippedModel) {
  for (const auto& [name, what] : take_solver_names()) {
    SCOPED_TRACE(name);
    const auto solver = make_take_solver(name);
    EXPECT_EQ(solver->info().joints.size(), 23u);
    EXPECT_EQ(solver->info().markers.size(), 41u);
    EXPECT_FALSE(what.empty());
  }
  EXPECT_EQ(make_take_solver("ik")->parameter_count(), 0);
  EXPECT_EQ(make_take_solver("resnet")->parameter_count(), 621775);
  // Per frame or causal: one solve serves both protocols; the centred filter and windows do not.
  EXPECT_TRUE(make_take_solver("ik")->causal());
  EXPECT_TRUE(make_take_solver("resnet")->causal());
  EXPECT_TRUE(make_take_solver("usolver-stream")->causal());
  EXPECT_FALSE(make_take_solver("resnet-sg")->causal());
  EXPECT_FALSE(make_take_solver("usolver")->causal());
}

TEST(TakeSolvers, AnUnknownNameOrAnotherArchitecturesFileIsBadInput) {
  try {
    make_take_solver("holden");
    FAIL() << "no error";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("no solver named 'holden' (known: usolver, usolver-stream, usolver-actor, resnet"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_take_solver("usolver", shipped("resnet-cmu41.safetensors")), BadInputError);
  EXPECT_THROW(make_take_solver("resnet", shipped("usolver-cmu41.safetensors")), BadInputError);
  EXPECT_THROW(make_take_solver("ik", shipped("usolver-cmu41.md")), BadInputError);
  try {  // usolver-actor runs actor models only
    make_take_solver("usolver-actor", shipped("usolver-cmu41-stream.safetensors"));
    FAIL() << "no error";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("not conditioned on the actor"), std::string::npos) << e.what();
  }
}

TEST(TakeSolvers, EveryAblationHasANameThatChecksItsFile) {
  const auto names = take_solver_list();
  for (const auto& ablation : NetworkConfig::ablations())
    EXPECT_NE(std::find(names.begin(), names.end(), "usolver-" + ablation), names.end()) << ablation;
  EXPECT_NE(std::find(names.begin(), names.end(), "usolver-no-acc"), names.end());
  // The shipped file, found through the data folder (build/share/usolver/models links to solver/models).
  EXPECT_EQ(std::filesystem::canonical(default_take_solver_model("usolver-tcn-man")),
            std::filesystem::canonical(shipped("ablations/tcn-man.safetensors")));
  // The shipped model has no ablation: it is what no-acc's file looks like, and no other's.
  EXPECT_NO_THROW(make_take_solver("usolver-no-acc", shipped("usolver-cmu41.safetensors")));
  try {
    make_take_solver("usolver-no-man", shipped("usolver-cmu41.safetensors"));
    FAIL() << "no error";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("no ablation, not the no-man this solver runs"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_take_solver("usolver-no-spatial", shipped("ablations/no-temporal.safetensors")), BadInputError);
}

// The live form of an actor model's solve: an actor scheduled from frame 0 is that actor's
// whole-take solve, an empty schedule the template's, and switching halfway gives each half its
// own actor (the stream's history carries over). Solvers that do not stream decline.
TEST(TakeSolvers, AnActorScheduleSolvesAsUsolverLiveWould) {
  const auto solver = make_take_solver("usolver-actor", {}, 16, 1);
  const ModelInfo& info = solver->info();
  const motion::MarkerTrajectories take = drifting_take(info.markers, 40);
  const fit::Actor tall = tall_actor(info);

  const std::vector<float> templ = solver->solve(take, Protocol::live, 120);
  EXPECT_EQ(solver->solve_with_actor_schedule(take, {}), templ);
  ASSERT_TRUE(solver->use_actor(tall));
  const std::vector<float> told = solver->solve(take, Protocol::live, 120);
  EXPECT_NE(told, templ);
  EXPECT_EQ(solver->solve_with_actor_schedule(take, {{0, tall}}), told);
  const auto switched = solver->solve_with_actor_schedule(take, {{20, tall}});
  const std::size_t half = static_cast<std::size_t>(20) * 23 * 9;
  EXPECT_TRUE(std::equal(switched.begin(), switched.begin() + half, templ.begin()));
  EXPECT_FALSE(std::equal(switched.begin() + half, switched.end(), templ.begin() + half));
  EXPECT_FALSE(make_take_solver("usolver", {}, 16, 1)->solves_actor_schedule());
  EXPECT_TRUE(make_take_solver("usolver", {}, 16, 1)->solve_with_actor_schedule(take, {{0, tall}}).empty());
  EXPECT_TRUE(make_take_solver("ik")->solve_with_actor_schedule(take, {{0, tall}}).empty());
}

// usolver-live's default: the streaming model, its poses only made rigid on the template until
// the subject's first actor, then refined onto each frame's markers on that actor.
TEST(TakeSolvers, AStreamingModelIsRefinedOnlyOnceTheScheduleHasAnActor) {
  const auto plain = make_take_solver("usolver-stream", {}, 16, 1);
  const auto refined = make_take_solver("usolver-stream", {}, 16, 1);
  ASSERT_TRUE(refined->solves_actor_schedule());
  ASSERT_TRUE(refined->refine_with_markers({}));
  const ModelInfo& info = plain->info();
  const motion::MarkerTrajectories take = drifting_take(info.markers, 40);
  const fit::Actor tall = tall_actor(info);
  const std::vector<float> templ = plain->solve(take, Protocol::live, 120);
  ASSERT_TRUE(refined->use_actor(tall));
  const std::vector<float> told = refined->solve(take, Protocol::live, 120);
  refined->use_layout(motion::load_marker_layout(motion::default_marker_layout_path()));  // the template again
  EXPECT_EQ(refined->solve_with_actor_schedule(take, {}), templ);
  const auto switched = refined->solve_with_actor_schedule(take, {{20, tall}});
  const std::size_t half = static_cast<std::size_t>(20) * 23 * 9;
  ASSERT_EQ(switched.size(), told.size());
  EXPECT_TRUE(std::equal(switched.begin(), switched.begin() + half, templ.begin()));
  EXPECT_TRUE(std::equal(switched.begin() + half, switched.end(), told.begin() + half));
  EXPECT_FALSE(std::equal(told.begin() + half, told.end(), templ.begin() + half));
}

// Issue 28, item 4: what every solver publishes is one rigid skeleton, the reference one until
// it is given an actor and the actor's after: each joint is its parent's plus the parent's
// rotation of the bone, in every frame.
TEST(TakeSolvers, EverySolversPoseIsForwardKinematicsOnTheSubjectsBones) {
  for (const std::string name : {"ik", "usolver", "usolver-stream", "usolver-actor", "resnet", "resnet-sg", "usolver-no-man"}) {
    SCOPED_TRACE(name);
    const auto solver = make_take_solver(name);
    const ModelInfo& info = solver->info();
    const motion::MarkerTrajectories take = drifting_take(info.markers, 48);
    const fit::Actor tall = tall_actor(info);
    for (const fit::Actor* actor : {static_cast<const fit::Actor*>(nullptr), &tall}) {
      if (actor) {
        ASSERT_TRUE(solver->use_actor(*actor));
      }
      for (Protocol p : {Protocol::offline, Protocol::live}) {
        const std::vector<float> y = solver->solve(take, p, 120);
        EXPECT_LT(fit::bone_length_sd_mm(y.data(), take.frame_count, info.parents), 0.1);
        if (name == "ik" && !actor) continue;  // its own calibration's bones
        double worst = 0;
        for (int t = 0; t < take.frame_count; ++t)
          for (int j = 1; j < 23; ++j) {
            const float* f = &y[static_cast<std::size_t>(t) * 23 * motion::kJointValues];
            const int P = info.parents[j];
            const motion::Vec3 bone = motion::joint_rotation(f + P * motion::kJointValues).transpose() *
                                      (motion::joint_position_mm(f + j * motion::kJointValues) - motion::joint_position_mm(f + P * motion::kJointValues));
            const motion::Vec3 expected = actor ? actor->body.bone_mm[j]
                                                : motion::Vec3(info.rest_offsets_mm[j * 3], info.rest_offsets_mm[j * 3 + 1], info.rest_offsets_mm[j * 3 + 2]);
            worst = std::max(worst, (bone - expected).norm());
          }
        EXPECT_LT(worst, 0.1) << (actor ? "the actor's bones" : "the reference bones");
      }
    }
  }
}
