#include "usolver/replay/c3d_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "test_paths.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
namespace fs = std::filesystem;

namespace {
fs::path samples() { return test::shared_dir() / "data/c3d/btk/Input/C3DSamples"; }

// Writes a minimal Intel C3D with int16 storage and the given frames of `points` points.
void write_c3d(const std::string& path, int points, std::int64_t frames, bool long_frames) {
  std::vector<std::uint8_t> f(1024, 0);
  auto put16 = [&](std::size_t at, int v) {
    f[at] = static_cast<std::uint8_t>(v & 0xff);
    f[at + 1] = static_cast<std::uint8_t>((v >> 8) & 0xff);
  };
  auto putf = [&](std::size_t at, float v) { std::memcpy(&f[at], &v, 4); };
  f[0] = 2;
  f[1] = 0x50;
  put16(2, points);
  put16(6, 1);
  put16(8, long_frames ? 65535 : static_cast<int>(frames));
  putf(12, 0.1f);  // int16 storage, 0.1 mm per count
  put16(16, 3);
  putf(20, 100.f);
  // Parameter section: group POINT (id 1) and, for long takes, TRIAL (id 2).
  std::size_t p = 512;
  f[p + 2] = 1;
  f[p + 3] = 84;
  p += 4;
  auto group = [&](const char* name, int id) {
    const auto n = std::strlen(name);
    f[p] = static_cast<std::uint8_t>(n);
    f[p + 1] = static_cast<std::uint8_t>(-id);
    std::memcpy(&f[p + 2], name, n);
    put16(p + 2 + n, 3);
    f[p + 4 + n] = 0;
    p += 5 + n;
  };
  auto param16 = [&](const char* name, int id, std::vector<int> values) {
    const auto n = std::strlen(name);
    f[p] = static_cast<std::uint8_t>(n);
    f[p + 1] = static_cast<std::uint8_t>(id);
    std::memcpy(&f[p + 2], name, n);
    const std::size_t body = 2 + 2 + 1 + 2 * values.size() + 1;
    put16(p + 2 + n, static_cast<int>(body));
    f[p + 4 + n] = 2;
    f[p + 5 + n] = 1;
    f[p + 6 + n] = static_cast<std::uint8_t>(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) put16(p + 7 + n + 2 * i, values[i]);
    p += 4 + n + body - 2;
  };
  group("POINT", 1);
  param16("USED", 1, {points});
  if (long_frames) {
    group("TRIAL", 2);
    param16("ACTUAL_START_FIELD", 2, {1, 0});
    param16("ACTUAL_END_FIELD", 2, {static_cast<int>(frames & 0xffff), static_cast<int>(frames >> 16)});
  }
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(f.data()), static_cast<std::streamsize>(f.size()));
  for (std::int64_t i = 0; i < frames; ++i)
    for (int k = 0; k < points; ++k) {
      const std::int16_t v[4] = {static_cast<std::int16_t>(i % 30000), static_cast<std::int16_t>(k), 7,
                                 static_cast<std::int16_t>(i % 10 == 0 ? -1 : 0)};
      out.write(reinterpret_cast<const char*>(v), sizeof v);
    }
}
// The BadInputError message reading `path` gives; empty if it read without one.
std::string read_error(const std::string& path) {
  try {
    read_c3d(path);
  } catch (const BadInputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(C3dReader, ReadsThePairedCmuTake) {
  USOLVER_REQUIRE_SHARED();
  const auto take = read_c3d((test::shared_dir() / "data/real/cmu-01_01/01_01.c3d").string());
  EXPECT_EQ(take.labels.size(), 42u);
  EXPECT_DOUBLE_EQ(take.rate_hz, 120.0);
  EXPECT_EQ(take.first_frame, 40);
  EXPECT_EQ(take.first_frame + take.frame_count - 1, 2790);
  std::size_t missing = 0;
  for (auto v : take.valid) missing += v == 0;
  const double fraction = static_cast<double>(missing) / static_cast<double>(take.valid.size());
  EXPECT_GT(fraction, 0.01);  // the data README: about 2.4 % of samples are missing
  EXPECT_LT(fraction, 0.04);
  // The subject stands inside a few-metre volume, Z up, in mm.
  const auto root = std::find(take.labels.begin(), take.labels.end(), "LFWT") - take.labels.begin();
  ASSERT_LT(root, 42);
  EXPECT_TRUE(take.is_valid(0, static_cast<int>(root)));
  EXPECT_GT(take.position(0, static_cast<int>(root))[2], 600.f);
  EXPECT_LT(take.position(0, static_cast<int>(root))[2], 1400.f);
}

TEST(C3dReader, ProcessorFormatsAndStorageAgree) {
  USOLVER_REQUIRE_SHARED();
  const auto dir = samples() / "c3d.org/sample02";
  const auto ref = read_c3d((dir / "pc_real.c3d").string());
  for (const char* name : {"pc_int.c3d", "Dec_real.c3d", "DEC_INT.C3D", "sgi_real.c3d", "sgi_int.c3d"}) {
    SCOPED_TRACE(name);
    const auto t = read_c3d((dir / name).string());
    ASSERT_EQ(t.point_count, ref.point_count);
    ASSERT_EQ(t.frame_count, ref.frame_count);
    EXPECT_EQ(t.labels, ref.labels);
    EXPECT_DOUBLE_EQ(t.rate_hz, ref.rate_hz);
    double worst = 0;
    for (std::size_t i = 0; i < t.positions_mm.size(); ++i)
      if (t.valid[i / 3] && ref.valid[i / 3]) worst = std::max(worst, double(std::abs(t.positions_mm[i] - ref.positions_mm[i])));
    EXPECT_LT(worst, 0.5);  // int16 storage quantises to the POINT:SCALE step
  }
  EXPECT_EQ(read_c3d((dir / "Dec_real.c3d").string()).processor, "DEC");
  EXPECT_EQ(read_c3d((dir / "sgi_int.c3d").string()).processor, "MIPS");
}

TEST(C3dReader, EveryShippedSampleReadsOrFailsClearly) {
  USOLVER_REQUIRE_SHARED();
  int read = 0, refused = 0;
  for (const auto& e : fs::recursive_directory_iterator(test::shared_dir() / "data")) {
    auto ext = e.path().extension().string();
    for (auto& c : ext) c = static_cast<char>(std::tolower(c));
    if (ext != ".c3d") continue;
    SCOPED_TRACE(e.path().string());
    try {
      const auto t = read_c3d(e.path().string());
      EXPECT_EQ(t.labels.size(), static_cast<std::size_t>(t.point_count));
      EXPECT_EQ(t.positions_mm.size(), static_cast<std::size_t>(t.frame_count * t.point_count * 3));
      for (float v : t.positions_mm) ASSERT_TRUE(std::isfinite(v));
      ++read;
    } catch (const BadInputError& err) {
      EXPECT_NE(std::string(err.what()).find(e.path().string()), std::string::npos) << err.what();
      ++refused;
    }
  }
  EXPECT_GT(read, 40);
  EXPECT_GE(refused, 1);  // at least Empty.c3d
}

TEST(C3dReader, EmptyFileIsAClearError) {
  USOLVER_REQUIRE_SHARED();
  const auto error = read_error((samples() / "others/Empty.c3d").string());
  EXPECT_NE(error.find("0 bytes"), std::string::npos) << error;
}

TEST(C3dReader, BrokenSamplesNeverCrash) {
  USOLVER_REQUIRE_SHARED();
  for (const char* name : {"mocap36.c3d", "parameterOverflow.c3d", "badParameterOffset.c3d", "Res16bits.c3d"}) {
    SCOPED_TRACE(name);
    try {
      const auto t = read_c3d((samples() / "others" / name).string());
      EXPECT_EQ(t.labels.size(), static_cast<std::size_t>(t.point_count));
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos);
    }
  }
}

TEST(C3dReader, LabelsPrefixedAndUnlabelled) {
  USOLVER_REQUIRE_SHARED();
  const auto t = read_c3d((test::shared_dir() / "data/real/unpaired/HDM_bd_05-01_01_120.c3d").string());
  EXPECT_EQ(t.labels[0], "*0");
  EXPECT_NE(std::find(t.labels.begin(), t.labels.end(), "Bastian:LFHD"), t.labels.end());
}

TEST(C3dReader, TakesLongerThan65535Frames) {
  test::ScratchDir dir;
  const auto path = dir / "long.c3d";
  write_c3d(path, 2, 70000, true);
  const auto t = read_c3d(path);
  EXPECT_EQ(t.frame_count, 70000);
  EXPECT_EQ(t.point_count, 2);
  EXPECT_FALSE(t.is_valid(0, 0));  // negative residual = missing
  EXPECT_TRUE(t.is_valid(1, 0));
  EXPECT_NEAR(t.position(69999, 0)[0], (69999 % 30000) * 0.1f, 1e-3);
  EXPECT_NEAR(t.position(5, 1)[1], 0.1f, 1e-6);
}

TEST(C3dReader, TruncatedDataIsAClearError) {
  test::ScratchDir dir;
  const auto path = dir / "cut.c3d";
  write_c3d(path, 3, 100, false);
  fs::resize_file(path, fs::file_size(path) - 100);
  const auto error = read_error(path);
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
}

TEST(C3dReader, NotAC3dFile) {
  test::ScratchDir dir;
  const auto path = dir / "text.c3d";
  std::ofstream(path) << std::string(600, 'x');
  EXPECT_THROW(read_c3d(path), BadInputError);
  EXPECT_THROW(read_c3d(dir / "absent.c3d"), BadInputError);
}
