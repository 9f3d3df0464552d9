#include <gtest/gtest.h>

#include <fstream>

#include "test_paths.hpp"
#include "tiny_model_info.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/network/trainer.hpp"
#include "usolver/network/usolver_model.hpp"
#include "usolver/core/errors.hpp"

using namespace usolver;
using namespace usolver::network;

namespace {

ModelInfo tiny_info() {
  ModelInfo info = test::tiny_model_info(8, false);
  info.training = R"({"seed": 3})";
  return info;
}

std::string error_of(const std::string& path) {
  try {
    UsolverModel::load(path);
  } catch (const BadInputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(UsolverModel, RoundTripsAndSolvesInTheWorldFrame) {
  test::ScratchDir dir;
  const ModelInfo info = tiny_info();
  Trainer t(info, TrainOptions{});
  t.save_model(dir / "m.safetensors", info);
  UsolverModel m = UsolverModel::load(dir / "m.safetensors");
  EXPECT_EQ(m.info().markers, info.markers);
  EXPECT_EQ(m.info().joints, info.joints);
  EXPECT_EQ(m.info().parents, info.parents);
  EXPECT_EQ(m.info().training, info.training);
  EXPECT_EQ(m.frames(), 8);
  EXPECT_EQ(m.parameter_count(), t.parameter_count());
  // A translation of every marker moves every joint by the same amount (centring), and the
  // trainer's predictions are the model's.
  std::vector<float> x(8 * 4 * 3), moved(x.size()), y(8 * 2 * 9), y2(y.size());
  std::vector<std::uint8_t> observed(8 * 4, 1);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(100 * std::sin(0.7 * i));
  for (std::size_t i = 0; i < x.size(); ++i) moved[i] = x[i] + (i % 3 == 0 ? 2000.f : 0.f);
  m.solve(1, x.data(), observed.data(), y.data());
  m.solve(1, moved.data(), observed.data(), y2.data());
  for (int i = 0; i < 8 * 2; ++i) {
    EXPECT_NEAR(y2[i * 9 + 6] - y[i * 9 + 6], 2000.f, 0.01f);
    EXPECT_NEAR(y2[i * 9 + 0], y[i * 9 + 0], 1e-5f);
  }
  usolver::motion::WindowBatch b;
  b.size = 1, b.frames = 8, b.markers = 4, b.joints = 2, b.x = x, b.observed = observed, b.y = y;
  std::vector<float> from_trainer;
  t.predict(b, from_trainer);
  for (std::size_t i = 0; i < y.size(); ++i) EXPECT_NEAR(from_trainer[i], y[i], 1e-3f);
}

TEST(UsolverModel, TruncatedForeignAndMismatchedFilesAreRefused) {
  test::ScratchDir dir;
  const ModelInfo info = tiny_info();
  Trainer(info, TrainOptions{}).save_model(dir / "m.safetensors", info);
  // Truncated.
  std::ifstream in(dir / "m.safetensors", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(dir / "cut.safetensors", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_NE(error_of(dir / "cut.safetensors").find("cut.safetensors"), std::string::npos);
  // A safetensors file that is not a usolver model.
  TensorFile foreign;
  foreign.tensors["w"] = {{1}, {1.f}};
  write_safetensors(dir / "foreign.safetensors", foreign);
  EXPECT_NE(error_of(dir / "foreign.safetensors").find("not a usolver model"), std::string::npos);
  // The config says one shape, a tensor another.
  TensorFile f = read_safetensors(dir / "m.safetensors");
  f.tensors["head.weight"].shape = {3, 3};
  f.tensors["head.weight"].values.resize(9);
  write_safetensors(dir / "shape.safetensors", f);
  EXPECT_NE(error_of(dir / "shape.safetensors").find("tensor head.weight has shape [3,3]"), std::string::npos);
  f = read_safetensors(dir / "m.safetensors");
  f.tensors.erase("embed.weight");
  write_safetensors(dir / "missing.safetensors", f);
  EXPECT_NE(error_of(dir / "missing.safetensors").find("lacks tensor embed.weight"), std::string::npos);
  f = read_safetensors(dir / "m.safetensors");
  f.metadata["markers"] = R"(["A"])";
  write_safetensors(dir / "names.safetensors", f);
  EXPECT_NE(error_of(dir / "names.safetensors").find("expected 4 marker names"), std::string::npos);
  EXPECT_NE(error_of(dir / "absent.safetensors").find("cannot open"), std::string::npos);
}

// The slow reference BLAS makes every solve and training step 10-15x slower: the BLAS LibTorch
// loaded must be OpenBLAS (or MKL), never the reference implementation.
TEST(UsolverModel, FastBlasIsLoaded) {
  EXPECT_GT(measure_matmul_gflops(), 0.0);  // loads the BLAS
  std::ifstream maps("/proc/self/maps");
  std::string line, blas;
  while (std::getline(maps, line))
    if (line.find("libblas") != std::string::npos || line.find("openblas") != std::string::npos || line.find("mkl") != std::string::npos)
      blas = line.substr(line.find('/'));
  ASSERT_FALSE(blas.empty()) << "no BLAS library is mapped";
  EXPECT_TRUE(blas.find("openblas") != std::string::npos || blas.find("mkl") != std::string::npos)
      << "LibTorch uses " << blas << ": the slow reference BLAS; install libopenblas0-openmp (scripts/setup.sh)";
}
