#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::network;

namespace {

std::string error_of(const std::string& path) {
  try {
    read_safetensors(path);
  } catch (const BadInputError& e) {
    return e.what();
  }
  return "no error";
}

void write_raw(const std::string& path, const std::string& header, const std::string& data) {
  std::ofstream out(path, std::ios::binary);
  const std::uint64_t n = header.size();
  out.write(reinterpret_cast<const char*>(&n), 8);
  out << header << data;
}

}  // namespace

TEST(Safetensors, RoundTripsTensorsAndMetadata) {
  test::ScratchDir dir;
  TensorFile f;
  f.metadata["format"] = "x";
  f.tensors["a.weight"] = {{2, 3}, {1, 2, 3, 4, 5, 6}};
  f.tensors["b"] = {{1}, {-0.5f}};
  write_safetensors(dir / "m.safetensors", f);
  const TensorFile g = read_safetensors(dir / "m.safetensors");
  EXPECT_EQ(g.metadata.at("format"), "x");
  EXPECT_EQ(g.tensors.at("a.weight").shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(g.tensors.at("a.weight").values, f.tensors["a.weight"].values);
  EXPECT_EQ(g.tensors.at("b").values, std::vector<float>{-0.5f});
  // The header length is 8-aligned, as the format recommends, and it is plain JSON.
  std::ifstream in(dir / "m.safetensors", std::ios::binary);
  std::uint64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), 8);
  EXPECT_EQ(n % 8, 0u);
}

TEST(Safetensors, BrokenFilesSayWhatIsWrong) {
  test::ScratchDir dir;
  EXPECT_NE(error_of(dir / "absent"), "no error");
  std::ofstream(dir / "short") << "abc";
  EXPECT_NE(error_of(dir / "short").find("expected at least 8 bytes"), std::string::npos);
  write_raw(dir / "long_header", std::string(100, ' '), "");
  std::ofstream(dir / "long_header", std::ios::binary | std::ios::in) << "\xff\xff\xff\xff";
  EXPECT_NE(error_of(dir / "long_header").find("does not fit"), std::string::npos);
  write_raw(dir / "not_json", "{nope", "");
  EXPECT_NE(error_of(dir / "not_json").find("not JSON"), std::string::npos);
  write_raw(dir / "f16", R"({"w": {"dtype": "F16", "shape": [1], "data_offsets": [0, 2]}})", "ab");
  EXPECT_NE(error_of(dir / "f16").find("expected dtype F32, got F16"), std::string::npos);
  write_raw(dir / "overrun", R"({"w": {"dtype": "F32", "shape": [4], "data_offsets": [0, 16]}})", "abcd");
  EXPECT_NE(error_of(dir / "overrun").find("outside"), std::string::npos);
  write_raw(dir / "shape", R"({"w": {"dtype": "F32", "shape": [3], "data_offsets": [0, 4]}})", "abcd");
  EXPECT_NE(error_of(dir / "shape").find("4 bytes for 3 floats"), std::string::npos);
}
