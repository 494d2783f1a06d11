#pragma once
/// \file child_process.hpp
/// The `aerobat` executable (AEROBAT_EXE) as a child process of a test: started with its
/// stdout and stderr in files, signalled, waited for with a limit.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "integration_support.hpp"

extern char** environ;

namespace aerobat::apps::test {

/// A child process with stdout and stderr in files.
struct Child {
  pid_t pid = -1;
  std::filesystem::path out, err;
  bool reaped = false;
  int status = 0;
  /// True once the child exited (reaped here).
  bool poll() {
    if (!reaped && pid > 0 && waitpid(pid, &status, WNOHANG) == pid) reaped = true;
    return reaped;
  }
};

/// Start AEROBAT_EXE with `args`, its stdout and stderr in `dir`/`name`.out and .err.
inline Child spawn(const std::vector<std::string>& args, const std::filesystem::path& dir, const std::string& name) {
  Child c;
  c.out = dir / (name + ".out");
  c.err = dir / (name + ".err");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all = {AEROBAT_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (posix_spawn(&c.pid, AEROBAT_EXE, &fa, nullptr, argv.data(), environ) != 0) c.pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return c;
}

/// Exit code, or -1 (and the child killed) when it has not exited within `limit`.
inline int waitExit(Child& c, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (c.poll()) return WIFEXITED(c.status) ? WEXITSTATUS(c.status) : -2;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(c.pid, SIGKILL);
  waitpid(c.pid, &c.status, 0);
  c.reaped = true;
  return -1;
}

/// Wait until the child's stdout contains `text` (true), or it exited or `limit` passed (false).
inline bool waitForText(Child& c, const std::string& text, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (readFile(c.out).find(text) != std::string::npos) return true;
    if (c.poll()) return readFile(c.out).find(text) != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace aerobat::apps::test
