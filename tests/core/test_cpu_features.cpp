#include "usolver/core/cpu_features.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "process.hpp"
#include "test_paths.hpp"

using namespace usolver;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

// "auto" builds for what the building machine runs, and the tests run where they were built: a
// feature reported missing here would make every tool refuse to start.
TEST(CpuFeatures, TheMachineThatBuiltTheTestsLacksNothing) {
  EXPECT_STREQ(missing_cpu_features(), "");
  EXPECT_TRUE(cpu_checked_at_start);
}

namespace {

std::string on_path(const std::string& program) {
  std::istringstream dirs(std::getenv("PATH") ? std::getenv("PATH") : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && fs::exists(fs::path(dir) / program)) return (fs::path(dir) / program).string();
  return "";
}

// `binary` under qemu-x86_64 emulating a Nehalem: SSE4.2, no AVX, AVX2, FMA or BMI2.
test::Run on_nehalem(const std::string& qemu, const test::ScratchDir& dir, const std::string& binary,
                     std::vector<std::string> args) {
  args.insert(args.begin(), {"-cpu", "Nehalem", binary});
  return test::run_to_end(qemu, std::move(args), dir / "out", dir / "err", 120s);
}

}  // namespace

// On a CPU without the build's instructions a tool exits with code 6 and says why, and the C ABI
// fails create() with USOLVER_ERROR_CPU, instead of dying on an illegal instruction; a baseline
// build (-DUSOLVER_ARCH=x86-64) runs there.
TEST(CpuFeatures, AnOlderCpuGetsAnErrorNotACrash) {
  const std::string qemu = on_path("qemu-x86_64");
  if (qemu.empty()) GTEST_SKIP() << "qemu-x86_64 is not installed (apt-get install qemu-user): no older CPU to try";
  test::ScratchDir dir;
  const auto tool = on_nehalem(qemu, dir, (test::bin_dir() / "usolver-replay").string(), {"--version"});
  const auto host = on_nehalem(qemu, dir, (test::bin_dir() / "c_api_on_old_cpu").string(), {});
#ifdef USOLVER_NEEDS_X86_64_V3
  EXPECT_EQ(tool.rc, 6) << tool.err;
  EXPECT_NE(tool.err.find("this CPU lacks: AVX2 FMA BMI2"), std::string::npos) << tool.err;
  EXPECT_EQ(host.rc, 0) << host.err;
  EXPECT_NE(host.out.find("create -5: libusolver.so was built for instructions this CPU lacks: AVX2"), std::string::npos)
      << host.out << host.err;
#else
  EXPECT_EQ(tool.rc, 0) << tool.err;
  EXPECT_EQ(host.rc, 0) << host.err;
  EXPECT_NE(host.out.find("create 0: ok"), std::string::npos) << host.out << host.err;
#endif
}
