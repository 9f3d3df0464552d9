#include "usolver/replay/recording.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;

TEST(Recording, RoundTripIsByteExact) {
  test::ScratchDir dir;
  const auto path = dir / "r.urec";
  std::vector<RecordedMessage> in;
  for (int i = 0; i < 100; ++i)
    in.push_back({static_cast<std::uint64_t>(i) * 1000, "pose/s" + std::to_string(i % 3),
                  std::vector<std::uint8_t>(static_cast<std::size_t>(i), static_cast<std::uint8_t>(i))});
  {
    RecordingWriter w(path);
    for (const auto& m : in) w.write(m);
    EXPECT_EQ(w.count(), 100u);
  }
  EXPECT_TRUE(is_recording(path));
  RecordingReader r(path);
  RecordedMessage m;
  for (const auto& e : in) {
    ASSERT_TRUE(r.next(m));
    EXPECT_EQ(m.receive_time_ns, e.receive_time_ns);
    EXPECT_EQ(m.topic, e.topic);
    EXPECT_EQ(m.payload, e.payload);
  }
  EXPECT_FALSE(r.next(m));
  EXPECT_FALSE(r.truncated_tail());
}

TEST(Recording, CutOffTailEndsCleanly) {
  test::ScratchDir dir;
  const auto path = dir / "r.urec";
  {
    RecordingWriter w(path);
    w.write({1, "a", {1, 2, 3, 4}});
    w.write({2, "b", {5, 6, 7, 8}});
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 2);
  RecordingReader r(path);
  RecordedMessage m;
  EXPECT_TRUE(r.next(m));
  EXPECT_FALSE(r.next(m));
  EXPECT_TRUE(r.truncated_tail());
}

TEST(Recording, ForeignFilesAreRefused) {
  test::ScratchDir dir;
  std::ofstream(dir / "x.urec") << "definitely not a recording";
  EXPECT_FALSE(is_recording(dir / "x.urec"));
  EXPECT_THROW(RecordingReader(dir / "x.urec"), BadInputError);
  EXPECT_THROW(RecordingReader(dir / "absent"), BadInputError);
  EXPECT_THROW(RecordingWriter(dir / "no/such/dir/r.urec"), BadInputError);
}
