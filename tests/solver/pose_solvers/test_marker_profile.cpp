#include "usolver/solver/marker_profile.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;

TEST(MarkerProfile, ShippedProfileIsTheCmu41Set) {
  const auto p = load_marker_profile(default_profile_path());
  EXPECT_EQ(p.name, "cmu41");
  EXPECT_EQ(p.markers.size(), 41u);
  EXPECT_EQ(p.skeleton.joint_names.front(), "root");
  EXPECT_EQ(p.skeleton.parents.front(), -1);
  EXPECT_EQ(p.cluster.size(), p.skeleton.joint_names.size());
  for (std::size_t j = 1; j < p.skeleton.parents.size(); ++j) EXPECT_LT(p.skeleton.parents[j], static_cast<int>(j));
}

namespace {
std::string error_of(const std::string& json) {
  test::ScratchDir dir;
  const auto path = dir / "p.json";
  std::ofstream(path) << json;
  try {
    load_marker_profile(path);
  } catch (const BadInputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MarkerProfile, BadProfilesSayWhatIsWrong) {
  EXPECT_NE(error_of("{").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of(R"({"name":"x","markers":["A","A"],"joints":[]})").find("unique"), std::string::npos);
  const std::string unknown = R"({"name":"x","markers":["A"],"joints":[{"name":"root","parent":null,
    "rest_offset_mm":[0,0,0],"position":{"B":1},"aim":{"A":1},"lateral":[{"A":1},{"A":1}]}]})";
  EXPECT_NE(error_of(unknown).find("got 'B'"), std::string::npos);
  const std::string weights = R"({"name":"x","markers":["A"],"joints":[{"name":"root","parent":null,
    "rest_offset_mm":[0,0,0],"position":{"A":0.5},"aim":{"A":1},"lateral":[{"A":1},{"A":1}]}]})";
  EXPECT_NE(error_of(weights).find("summing to 1"), std::string::npos);
  EXPECT_NE(error_of(R"({"name":"x","markers":["A"]})").find("missing"), std::string::npos);
  EXPECT_NE(error_of(R"({"name":"x","markers":["A"],"joints":[]})").find("at least one joint"), std::string::npos);
}
