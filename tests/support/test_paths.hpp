#pragma once
// Where tests find the shared data, the built tools and scratch space.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace usolver::test {

inline std::filesystem::path shared_dir() { return USOLVER_SHARED_DIR; }
inline std::filesystem::path bin_dir() { return USOLVER_BIN_DIR; }
inline std::filesystem::path source_dir() { return USOLVER_SOURCE_DIR; }

/// A loopback TCP port nothing listens on just now (the kernel's pick for a moment's bind), for a
/// test whose tools must bind a fixed tcp:// endpoint; "tcp://127.0.0.1:PORT".
inline std::string free_loopback_endpoint() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = 0;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 && ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  if (fd >= 0) ::close(fd);
  return "tcp://127.0.0.1:" + std::to_string(port);
}

/// A fresh scratch folder under the system temp dir, removed when the test's object dies.
class ScratchDir {
 public:
  ScratchDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("usolver-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  static int& counter() {
    static int c = 0;
    return c;
  }
  std::filesystem::path path_;
};

}  // namespace usolver::test

/// Skips the current test when ../shared is not there (CI has it, so there it runs).
#define USOLVER_REQUIRE_SHARED()                                                          \
  do {                                                                                    \
    if (!std::filesystem::exists(::usolver::test::shared_dir() / "data"))                 \
      GTEST_SKIP() << "shared data not found at " << ::usolver::test::shared_dir()        \
                   << " (tests that read the real captures need ../shared)";             \
  } while (0)
