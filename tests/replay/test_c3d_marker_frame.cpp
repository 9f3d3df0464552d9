#include "usolver/replay/c3d_marker_frame.hpp"

#include <gtest/gtest.h>

#include "test_paths.hpp"

using namespace usolver;

TEST(C3dMarkerFrame, AFrameOfARealCaptureAsACaptureSystemSendsIt) {
  const auto take = read_c3d((test::source_dir() / "replay/data/cmu_01_01.c3d").string());
  MarkerFrame f;
  f.subject = "kept";
  for (std::int64_t i : {std::int64_t{0}, take.frame_count - 1}) {
    fill_marker_frame(take, i, f);
    EXPECT_EQ(f.subject, "kept");  // the caller's
    EXPECT_EQ(f.frame_number, take.first_frame + i);
    EXPECT_EQ(f.names, take.labels);
    ASSERT_EQ(f.positions_mm.size(), static_cast<std::size_t>(take.point_count));
    ASSERT_TRUE(f.timecode);
    EXPECT_EQ(f.timecode->frames, timecode_for_frame(f.frame_number, take.rate_hz)->frames);
    for (int p = 0; p < take.point_count; ++p) {
      const auto k = static_cast<std::size_t>(p);
      EXPECT_EQ(f.positions_mm[k].z, take.position(i, p)[2]);
      EXPECT_EQ(f.validity[k], take.is_valid(i, p) ? MarkerValidity::valid : MarkerValidity::occluded);
    }
  }
}
