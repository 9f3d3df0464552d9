#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <iterator>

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
  fs::permissions(dir / "secret_only", fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(load_curve_key_file((dir / "secret_only").string()).public_key, a.public_key);
  write(dir / "mismatch", "public-key = \"" + b.public_key + "\"\nsecret-key = \"" + a.secret_key + "\"\n");
  fs::permissions(dir / "mismatch", fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_THROW(load_curve_key_file((dir / "mismatch").string()), BadInputError);
  fs::remove_all(dir);
}

TEST(CurveKeys, AMalformedFileNamesItsLineAndTheOtherKeysStillCount) {
  const auto dir = fresh_dir("bad");
  const auto good = generate_curve_key_pair();
  save_curve_key_files(dir.string(), "good", good);
  write(dir / "bad.key", "# a comment\ncurve\n    public-key = \"short\x01\"\n");
  std::vector<std::string> problems;
  EXPECT_EQ(load_allowed_curve_keys(dir.string(), &problems), std::vector<std::string>{good.public_key});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("bad.key:3: expected a 40-character Z85 public-key"), std::string::npos) << problems[0];
  EXPECT_EQ(problems[0].find('\x01'), std::string::npos) << "raw control bytes reach the log";
  write(dir / "empty.key", "nothing here\n");
  EXPECT_THROW(load_curve_key_file((dir / "empty.key").string()), BadInputError);
  EXPECT_THROW(load_curve_key_file((dir / "absent.key").string()), BadInputError);
  EXPECT_THROW(load_allowed_curve_keys((dir / "absent").string()), BadInputError);
  fs::remove_all(dir);
}

// Issue 30, finding 2: a FIFO, a huge file or a link to /dev/zero in the client directory blocked
// the ZAP thread (RSS to 4.2 GB, handshakes hung 32 s). Only small regular files are read.
TEST(CurveKeys, AFifoAHugeFileAndADeviceAreSkippedWithoutBlocking) {
  const auto dir = fresh_dir("odd");
  const auto good = generate_curve_key_pair();
  save_curve_key_files(dir.string(), "good", good);
  ASSERT_EQ(::mkfifo((dir / "fifo.key").c_str(), 0644), 0);
  fs::create_symlink("/dev/zero", dir / "zero.key");
  {
    std::ofstream huge(dir / "huge.key");
    huge << "public-key = \"" << good.public_key << "\"\n" << std::string(max_key_file_bytes, '#');
  }
  std::vector<std::string> problems;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(load_allowed_curve_keys(dir.string(), &problems), std::vector<std::string>{good.public_key});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2)) << "a reader blocked";
  ASSERT_EQ(problems.size(), 3u);
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_NE(all.find("fifo.key: expected a regular key file, got a FIFO"), std::string::npos) << all;
  EXPECT_NE(all.find("zero.key: expected a regular key file, got a device"), std::string::npos) << all;
  EXPECT_NE(all.find("huge.key: expected a key file of at most 65536 bytes"), std::string::npos) << all;
  EXPECT_THROW(load_curve_key_file("/dev/zero"), BadInputError);  // --curve-key /dev/zero: refused at once
  fs::remove_all(dir);
}

// Issue 30, finding 3: usolver-keygen opened the secret with the default mode and chmod-ed it
// afterwards, and followed a link planted at NAME.key_secret.
TEST(CurveKeys, TheSecretIsPrivateFromItsFirstByteAndNoLinkIsFollowed) {
  const auto dir = fresh_dir("link");
  const auto keys = generate_curve_key_pair();
  const mode_t old_umask = ::umask(0);  // the most permissive a user could have
  save_curve_key_files(dir.string(), "open", keys);
  ::umask(old_umask);
  EXPECT_EQ(fs::status(dir / "open.key_secret").permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);

  write(dir / "attacker-target", "untouched\n");
  fs::create_symlink(dir / "attacker-target", dir / "planted.key_secret");
  for (bool replace : {false, true}) {
    try {
      save_curve_key_files(dir.string(), "planted", keys, replace);
      FAIL() << "a planted link was written through";
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find("planted.key_secret: is a symbolic link"), std::string::npos) << e.what();
    }
  }
  std::ifstream target(dir / "attacker-target");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(target), {}), "untouched\n");
  EXPECT_FALSE(fs::exists(dir / "planted.key")) << "half a pair was left behind";

  EXPECT_THROW(save_curve_key_files(dir.string(), "open", keys), BadInputError);  // exists
  const auto other = generate_curve_key_pair();
  save_curve_key_files(dir.string(), "open", other, true);                        // --force
  EXPECT_EQ(load_curve_key_file((dir / "open.key_secret").string()).secret_key, other.secret_key);
  fs::remove_all(dir);
}

TEST(CurveKeys, ASecretOthersCanReadIsRefusedWithTheFix) {
  const auto dir = fresh_dir("mode");
  const auto keys = generate_curve_key_pair();
  save_curve_key_files(dir.string(), "stage", keys);
  fs::permissions(dir / "stage.key_secret", fs::perms::owner_read | fs::perms::owner_write | fs::perms::others_read);
  try {
    load_curve_key_file((dir / "stage.key_secret").string());
    FAIL() << "a world-readable secret was accepted";
  } catch (const BadInputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("other users can read or write (mode 0604)"), std::string::npos) << what;
    EXPECT_NE(what.find("chmod 600"), std::string::npos) << what;
  }
  EXPECT_EQ(load_curve_key_file((dir / "stage.key").string()).public_key, keys.public_key);  // public halves may be shared
  fs::remove_all(dir);
}
