#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "test_paths.hpp"
#include "usolver/motion/data_split.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::motion;

TEST(DataSplit, EveryManifestSubjectIsInExactlyOneSplit) {
  USOLVER_REQUIRE_SHARED();
  const DataSplit split = load_data_split(default_data_split_path());
  const auto manifest = read_manifest((test::shared_dir() / "data/motion/manifest.csv").string());
  EXPECT_EQ(manifest.size(), 369u);  // 28.7 min: CMU 01_10..01_14 and subject 03 (in train) joined the 360
  std::set<std::string> seen[3];
  for (const auto& e : manifest) {
    EXPECT_EQ(e.fps, 120);
    seen[static_cast<int>(split.of(e.subject))].insert(e.subject);
  }
  // Held out: two CMU subjects and one HDM05 actor.
  EXPECT_EQ(seen[static_cast<int>(Split::test)], (std::set<std::string>{"13", "14", "hdm05-mm"}));
  EXPECT_EQ(seen[static_cast<int>(Split::validation)].size(), 2u);
  EXPECT_GT(seen[static_cast<int>(Split::train)].size(), 10u);
}

TEST(DataSplit, OverlapsAndUnknownSubjectsAreErrors) {
  test::ScratchDir dir;
  std::ofstream(dir / "s.json") << R"({"train": ["a", "b"], "validation": ["c"], "test": ["b"]})";
  try {
    load_data_split(dir / "s.json");
    FAIL();
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("subject 'b' is in both train and test"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "t.json") << R"({"train": ["a"], "validation": [], "test": ["b"]})";
  const DataSplit d = load_data_split(dir / "t.json");
  EXPECT_EQ(d.of("b"), Split::test);
  EXPECT_THROW(d.of("z"), BadInputError);
  EXPECT_EQ(split_from_string("validation"), Split::validation);
  EXPECT_THROW(split_from_string("dev"), std::invalid_argument);
  std::ofstream(dir / "m.csv") << "amc,asf,subject,take,frames,fps,seconds\na.amc,a.asf,1,1_01,x,120,1\n";
  EXPECT_THROW(read_manifest(dir / "m.csv"), BadInputError);
}
