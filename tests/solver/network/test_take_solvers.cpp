#include "usolver/network/take_solvers.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "test_paths.hpp"
#include "usolver/network/network_config.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::network;

namespace {

std::string shipped(const std::string& file) { return (test::source_dir() / "solver/models" / file).string(); }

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
