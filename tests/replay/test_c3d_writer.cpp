#include <gtest/gtest.h>

#include "test_paths.hpp"
#include "usolver/replay/c3d_reader.hpp"
#include "usolver/replay/c3d_writer.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;

TEST(C3dWriter, RoundTripsThroughTheReader) {
  test::ScratchDir dir;
  C3dTake t;
  t.labels = {"LFHD", "RFHD", "A_LONGER_LABEL"};
  t.point_count = 3;
  t.rate_hz = 120;
  t.first_frame = 7;
  t.frame_count = 200;  // more than one data block
  for (int f = 0; f < t.frame_count; ++f)
    for (int p = 0; p < 3; ++p) {
      const bool ok = (f + p) % 9 != 0;
      t.valid.push_back(ok);
      for (int k = 0; k < 3; ++k) t.positions_mm.push_back(ok ? 1000.25f * k - 3.5f * f + p : 0.f);
    }
  write_c3d(dir / "a.c3d", t);
  const C3dTake r = read_c3d(dir / "a.c3d");
  EXPECT_EQ(r.labels, t.labels);
  EXPECT_EQ(r.rate_hz, 120);
  EXPECT_EQ(r.first_frame, 7);
  EXPECT_EQ(r.frame_count, 200);
  EXPECT_EQ(r.units, "mm");
  EXPECT_TRUE(r.float_storage);
  EXPECT_EQ(r.processor, "Intel");
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.valid, t.valid);
  EXPECT_EQ(r.positions_mm, t.positions_mm);
}

TEST(C3dWriter, RefusesWhatC3dCannotHold) {
  test::ScratchDir dir;
  C3dTake t;
  t.labels = {"A"};
  t.frame_count = 1;
  t.rate_hz = 100;
  t.positions_mm = {0, 0, 0};
  t.valid = {1};
  t.labels = {std::string(40, 'x')};
  EXPECT_THROW(write_c3d(dir / "b.c3d", t), BadInputError);
  t.labels = {"A"};
  t.frame_count = 70000;
  EXPECT_THROW(write_c3d(dir / "b.c3d", t), BadInputError);
  t.frame_count = 2;  // sample count does not match
  EXPECT_THROW(write_c3d(dir / "b.c3d", t), BadInputError);
  t.frame_count = 1;
  EXPECT_THROW(write_c3d("/nonexistent-dir/b.c3d", t), BadInputError);
}
