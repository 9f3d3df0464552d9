#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "usolver/core/errors.hpp"
#include "usolver/transport/curve_keys.hpp"

using namespace usolver;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const char* name) {
  const auto d = fs::temp_directory_path() / (std::string("usolver-curve-") + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
}  // namespace

TEST(CurveKeys, SavedFilesLoadBackAndTheSecretOneIsPrivate) {
  const auto dir = fresh_dir("save");
  const auto keys = generate_curve_key_pair();
  EXPECT_EQ(keys.public_key.size(), 40u);
  save_curve_key_files(dir.string(), "stage", keys);
  const auto both = load_curve_key_file((dir / "stage.key_secret").string());
  EXPECT_EQ(both.public_key, keys.public_key);
  EXPECT_EQ(both.secret_key, keys.secret_key);
  const auto pub = load_curve_key_file((dir / "stage.key").string());
  EXPECT_EQ(pub.public_key, keys.public_key);
  EXPECT_TRUE(pub.secret_key.empty());  // the file handed to peers holds no secret
  EXPECT_EQ(fs::status(dir / "stage.key_secret").permissions() & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  EXPECT_EQ(load_allowed_curve_keys(dir.string()), std::vector<std::string>{keys.public_key});  // .key files only
  fs::remove_all(dir);
}

TEST(CurveKeys, ASecretAloneGetsItsPublicHalfAndAMismatchIsRefused) {
  const auto dir = fresh_dir("derive");
  const auto a = generate_curve_key_pair(), b = generate_curve_key_pair();
  write(dir / "secret_only", "secret-key = \"" + a.secret_key + "\"\n");
  EXPECT_EQ(load_curve_key_file((dir / "secret_only").string()).public_key, a.public_key);
  write(dir / "mismatch", "public-key = \"" + b.public_key + "\"\nsecret-key = \"" + a.secret_key + "\"\n");
  EXPECT_THROW(load_curve_key_file((dir / "mismatch").string()), BadInputError);
  fs::remove_all(dir);
}

TEST(CurveKeys, AMalformedFileNamesItsLine) {
  const auto dir = fresh_dir("bad");
  write(dir / "bad.key", "# a comment\ncurve\n    public-key = \"short\x01\"\n");
  try {
    load_allowed_curve_keys(dir.string());
    FAIL() << "expected BadInputError";
  } catch (const BadInputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.key:3: expected a 40-character Z85 public-key"), std::string::npos) << what;
    EXPECT_EQ(what.find('\x01'), std::string::npos) << "raw control bytes reach the log";
  }
  write(dir / "empty.key", "nothing here\n");
  EXPECT_THROW(load_curve_key_file((dir / "empty.key").string()), BadInputError);
  EXPECT_THROW(load_curve_key_file((dir / "absent.key").string()), BadInputError);
  EXPECT_THROW(load_allowed_curve_keys((dir / "absent").string()), BadInputError);
  fs::remove_all(dir);
}
