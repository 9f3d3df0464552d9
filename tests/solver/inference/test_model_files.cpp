// Model files are validated as data, not trusted (issue 21, finding 3): each corruption below was
// once accepted (exit 0, or a LibTorch backtrace) and is now a BadInputError naming the file and
// saying "expected X, got Y".
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "test_paths.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/network/model_metadata.hpp"
#include "usolver/network/safetensors.hpp"
#include "usolver/network/streaming_model.hpp"

using namespace usolver;
using namespace usolver::network;

namespace {

std::string shipped() { return (test::source_dir() / "solver/models/usolver-cmu41-stream.safetensors").string(); }

// The message StreamingModel::load gives for `file`, or "" if it loaded.
std::string load_error(const std::string& file) {
  try {
    StreamingModel::load(file);
  } catch (const BadInputError& e) {
    return e.what();
  }
  return "";
}

// The shipped model with one metadata field replaced.
std::string with_metadata(const test::ScratchDir& dir, const std::string& key, const std::string& value) {
  TensorFile f = read_safetensors(shipped());
  f.metadata[key] = value;
  const std::string out = dir / (key + ".safetensors");
  write_safetensors(out, f);
  return out;
}

// The shipped file with its JSON header edited in place (the tensor bytes kept).
std::string with_header(const test::ScratchDir& dir, const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
  std::ifstream in(shipped(), std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  auto header = nlohmann::json::parse(std::string(bytes.data() + 8, n));
  edit(header);
  const std::string text = header.dump();
  const std::uint64_t m = text.size();
  const std::string out = dir / (name + ".safetensors");
  std::ofstream o(out, std::ios::binary);
  o.write(reinterpret_cast<const char*>(&m), 8);
  o << text;
  o.write(bytes.data() + 8 + n, static_cast<std::streamsize>(bytes.size() - 8 - n));
  return out;
}

std::string first_tensor(const nlohmann::json& header) {
  for (auto it = header.begin(); it != header.end(); ++it)
    if (it.key() != "__metadata__") return it.key();
  return "";
}

}  // namespace

TEST(ModelFiles, TheShippedModelLoads) { EXPECT_EQ(load_error(shipped()), ""); }

TEST(ModelFiles, BadHierarchiesAreRefused) {
  test::ScratchDir dir;
  const auto parents = nlohmann::json::parse(read_safetensors(shipped()).metadata.at("parents")).get<std::vector<int>>();
  const int J = static_cast<int>(parents.size());
  struct Case {
    const char* what;
    int joint, parent;
  };
  for (const Case c : {Case{"out of range", 5, J + 3}, Case{"self-parented", 5, 5}, Case{"cyclic", 1, 2},
                       Case{"no root", 0, 1}, Case{"a second root", 7, -1}}) {
    auto p = parents;
    p[static_cast<std::size_t>(c.joint)] = c.parent;
    const auto error = load_error(with_metadata(dir, "parents", nlohmann::json(p).dump()));
    EXPECT_NE(error.find("expected"), std::string::npos) << c.what << ": " << error;
    EXPECT_NE(error.find("parent"), std::string::npos) << c.what << ": " << error;
    EXPECT_NE(error.find("parents.safetensors"), std::string::npos) << "names the file: " << error;
  }
}

TEST(ModelFiles, DuplicatedNamesAreRefused) {
  test::ScratchDir dir;
  const auto f = read_safetensors(shipped());
  auto joints = nlohmann::json::parse(f.metadata.at("joints")).get<std::vector<std::string>>();
  joints[3] = joints[1];
  EXPECT_NE(load_error(with_metadata(dir, "joints", nlohmann::json(joints).dump())).find("unique joint names, got '" + joints[1] + "' twice"),
            std::string::npos);
  auto markers = nlohmann::json::parse(f.metadata.at("markers")).get<std::vector<std::string>>();
  markers[2] = markers[0];
  EXPECT_NE(load_error(with_metadata(dir, "markers", nlohmann::json(markers).dump())).find("unique marker names"), std::string::npos);
}

TEST(ModelFiles, ARateThatIsNotAPositiveNumberIsRefused) {
  test::ScratchDir dir;
  for (const char* rate : {"nan", "-120", "0", "inf"}) {
    const auto error = load_error(with_metadata(dir, "rate_hz", rate));
    EXPECT_NE(error.find("rate_hz"), std::string::npos) << rate << ": " << error;
  }
}

// Issue 21: a model naming a layout or skeleton profile this installation does not have.
TEST(ModelFiles, UnknownLayoutAndSkeletonProfileNamesAreRefused) {
  test::ScratchDir dir;
  const auto layout = load_error(with_metadata(dir, "layout", "cmu99"));
  EXPECT_NE(layout.find("expected a marker layout installed here ("), std::string::npos) << layout;
  EXPECT_NE(layout.find("cmu41"), std::string::npos) << "lists what is installed: " << layout;
  EXPECT_NE(layout.find("got 'cmu99'"), std::string::npos) << layout;
  const auto profile = load_error(with_metadata(dir, "skeleton_profile", "smpl-24"));
  EXPECT_NE(profile.find("expected skeleton profile 'cmu-asf-23' (layout cmu41's), got 'smpl-24'"), std::string::npos) << profile;
  EXPECT_EQ(load_error(with_metadata(dir, "layout", "cmu41-without-cmu-01_01")), "");  // every installed layout counts
}

TEST(ModelFiles, AHugeWindowIsRefusedBeforeAnythingIsAllocated) {
  test::ScratchDir dir;
  auto config = nlohmann::json::parse(read_safetensors(shipped()).metadata.at("config"));
  config["frames"] = 100000;
  const auto error = load_error(with_metadata(dir, "config", config.dump()));
  EXPECT_NE(error.find("expected frames in 1..1024, got 100000"), std::string::npos) << error;
}

TEST(ModelFiles, NonFiniteWeightsAreRefused) {
  test::ScratchDir dir;
  TensorFile f = read_safetensors(shipped());
  auto& [name, t] = *f.tensors.begin();
  t.values[t.values.size() / 2] = std::numeric_limits<float>::quiet_NaN();
  const std::string out = dir / "nan.safetensors";
  write_safetensors(out, f);
  const auto error = load_error(out);
  EXPECT_NE(error.find("tensor " + name + ": expected finite weights"), std::string::npos) << error;
}

TEST(ModelFiles, NonIntegerAndAliasedOffsetsAreRefused) {
  test::ScratchDir dir;
  const auto fractional = with_header(dir, "fractional", [](nlohmann::json& h) {
    auto& offsets = h[first_tensor(h)]["data_offsets"];
    offsets[1] = offsets[1].get<double>() + 0.5;
  });
  EXPECT_NE(load_error(fractional).find("expected integers in data_offsets"), std::string::npos) << load_error(fractional);
  const auto aliased = with_header(dir, "aliased", [](nlohmann::json& h) {
    // Two tensors of one size made to share the same bytes.
    std::string a, b;
    for (auto it = h.begin(); it != h.end() && b.empty(); ++it) {
      if (it.key() == "__metadata__") continue;
      for (auto jt = std::next(it); jt != h.end(); ++jt)
        if (jt.key() != "__metadata__" && jt.value()["shape"] == it.value()["shape"]) {
          a = it.key();
          b = jt.key();
          break;
        }
    }
    ASSERT_FALSE(b.empty());
    h[b]["data_offsets"] = h[a]["data_offsets"];
  });
  EXPECT_NE(load_error(aliased).find("overlap in the data"), std::string::npos) << load_error(aliased);
}
