#pragma once
// Runs the real executables from tests: spawn, signal, wait, with output captured to files.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace usolver::test {

class Process {
 public:
  Process(const std::string& program, std::vector<std::string> args, const std::string& out_path,
          const std::string& err_path)
      : out_(out_path), err_(err_path) {
    args.insert(args.begin(), program);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, program.c_str(), &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Process() {
    if (pid_ > 0 && !done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  void signal(int sig) { kill(pid_, sig); }
  /// Exit code, or -1 if it did not end within `timeout` (it is then killed), or 128+signal.
  int wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        done_ = true;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    done_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }

 private:
  static std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string out_, err_;
  pid_t pid_ = -1;
  bool done_ = false;
};

/// A program run to its end: exit code (as Process::wait gives it) and what it wrote.
struct Run {
  int rc;
  std::string out, err;
};

/// Runs `program` with `args` until it exits or `timeout` passes, output captured to the files.
inline Run run_to_end(const std::string& program, std::vector<std::string> args, const std::string& out_path,
                      const std::string& err_path, std::chrono::milliseconds timeout) {
  Process p(program, std::move(args), out_path, err_path);
  const int rc = p.wait(timeout);
  return {rc, p.out(), p.err()};
}

}  // namespace usolver::test
