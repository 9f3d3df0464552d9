#include "usolver/core/data_dir.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "test_paths.hpp"

using namespace usolver;
namespace fs = std::filesystem;

// Binaries find the shipped files beside their own folder, never through a source path compiled
// in: this test runs from build/bin, so build/share/usolver (links to the source tree's folders).
TEST(DataDir, IsShareUsolverBesideTheBinarysFolder) {
  unsetenv("USOLVER_DATA_DIR");
  EXPECT_EQ(fs::path(binary_dir()), fs::canonical(test::bin_dir()));
  EXPECT_EQ(fs::path(data_dir()), fs::path(binary_dir()).parent_path() / "share/usolver");
  EXPECT_TRUE(fs::exists(data_path("models/usolver-cmu41-stream.safetensors")));
  EXPECT_TRUE(fs::exists(data_path("profiles/cmu41.json")));
  EXPECT_TRUE(fs::exists(data_path("data/cmu_01_01.c3d")));
}

TEST(DataDir, TheEnvironmentOverridesIt) {
  setenv("USOLVER_DATA_DIR", "/somewhere/else", 1);
  EXPECT_EQ(data_dir(), "/somewhere/else");
  EXPECT_EQ(data_path("models/m.safetensors"), "/somewhere/else/models/m.safetensors");
  unsetenv("USOLVER_DATA_DIR");
}

// Issue 29 item 3: the developer tools' --data default is found at run time, not compiled in.
TEST(DataDir, SharedDataIsTheEnvironmentsElseBesideTheBuildTree) {
  setenv("USOLVER_SHARED_DIR", "/stage/shared", 1);
  EXPECT_EQ(shared_data_dir(), "/stage/shared/data");
  unsetenv("USOLVER_SHARED_DIR");
  const fs::path shared = test::shared_dir() / "data";
  if (!fs::exists(shared)) GTEST_SKIP() << "shared data not found at " << shared << " (CI has it)";
  // This test runs from <repo>/build/bin; the data sits at <repo>/../shared/data.
  EXPECT_EQ(fs::canonical(shared_data_dir()), fs::canonical(shared));
}
