#include <gtest/gtest.h>

#include "test_paths.hpp"
#include "usolver/motion/window_stream.hpp"

using namespace usolver;
using namespace usolver::motion;

namespace {

const WindowGenerator& validation_generator() {
  static const MotionLibrary lib = MotionLibrary::load((test::shared_dir() / "data").string(),
                                                       load_skeleton_profile(default_skeleton_profile_path()),
                                                       load_data_split(default_data_split_path()), {Split::validation}, 2);
  static const WindowGenerator gen(lib, Split::validation, load_marker_layout(default_marker_layout_path()), WindowConfig{});
  return gen;
}

}  // namespace

TEST(WindowStream, DeliversTheGeneratorsWindowsInOrderForAnyThreadCount) {
  USOLVER_REQUIRE_SHARED();
  const WindowGenerator& gen = validation_generator();
  std::vector<std::vector<float>> by_threads;
  for (int threads : {1, 3}) {
    WindowStream stream(gen, 4, threads, 100);
    WindowBatch b;
    std::vector<float> all;
    for (int i = 0; i < 5; ++i) {
      stream.next(b);
      EXPECT_EQ(b.first_index, 100u + 4u * i);
      EXPECT_EQ(b.size, 4);
      EXPECT_EQ(b.x.size(), 4u * 64 * 41 * 3);
      all.insert(all.end(), b.y.begin(), b.y.end());
    }
    by_threads.push_back(all);
  }
  EXPECT_EQ(by_threads[0], by_threads[1]);
  WindowSample s;
  gen.generate(100 + 4 * 4 + 3, s);  // the last window of the fifth batch
  EXPECT_TRUE(std::equal(s.y.begin(), s.y.end(), by_threads[0].end() - static_cast<std::ptrdiff_t>(s.y.size())));
}

TEST(WindowStream, StopsCleanlyWithBatchesInFlight) {
  USOLVER_REQUIRE_SHARED();
  const WindowGenerator& gen = validation_generator();
  for (int i = 0; i < 5; ++i) {
    WindowStream stream(gen, 8, 2, 0, 2);  // destroyed while workers wait for free slots
  }
  SUCCEED();
}
