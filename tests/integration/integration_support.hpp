#pragma once
/// \file integration_support.hpp
/// What the whole-stack tests share: where the source tree is, the shipped hallway mission,
/// running the `aerobat` executable (AEROBAT_EXE, set by tests/integration/CMakeLists.txt) and
/// reading the files it leaves.

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace aerobat::apps::test {

/// The source tree (AEROBAT_SOURCE_DIR, set by ctest), else the working directory.
inline std::filesystem::path sourceDir() {
  const char* d = std::getenv("AEROBAT_SOURCE_DIR");
  return d ? std::filesystem::path(d) : std::filesystem::current_path();
}

/// config/missions/hallway.yaml, absolute.
inline std::string hallway() { return (sourceDir() / "config/missions/hallway.yaml").string(); }

/// The whole content of a text file ("" when it cannot be read).
inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or values past U+10FFFF).
inline bool isValidUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    std::uint32_t cp = n == 1 ? c : c & (0x7F >> n);
    for (std::size_t k = 1; k < n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3F);
    }
    const std::uint32_t min[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n;
  }
  return true;
}

/// True when `s` holds a character XML 1.0 forbids (C0 controls but tab, LF and CR).
inline bool hasXmlForbiddenChar(const std::string& s) {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && u != '\n' && u != '\t' && u != '\r') return true;
  }
  return s.find("\xEF\xBF\xBE") != std::string::npos || s.find("\xEF\xBF\xBF") != std::string::npos;  // U+FFFE, U+FFFF
}

#ifdef AEROBAT_EXE
struct ProcResult {
  int code = -1;    ///< exit code; -1 when the process did not exit normally
  std::string out;  ///< stdout and stderr
};

/// Run `aerobat ARGS` through the shell and wait for it.
inline ProcResult runExe(const std::string& args) {
  const std::string cmd = std::string(AEROBAT_EXE) + " " + args + " 2>&1";
  ProcResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// How runExeArgv() ran `aerobat`.
struct ExecOptions {
  long max_file_bytes = -1;  ///< RLIMIT_FSIZE of the child (-1: unlimited); SIGXFSZ ignored
};

struct ExecResult {
  int code = -1;         ///< exit code; -1 when the process did not exit normally
  std::string out;       ///< stdout and stderr
  long max_rss_kib = 0;  ///< peak resident set of the process (wait4)
};

/// Run `aerobat ARGV...` without a shell (arguments passed byte for byte) and wait for it.
inline ExecResult runExeArgv(const std::vector<std::string>& args, const ExecOptions& opt = {}) {
  ExecResult r;
  const std::string log = std::filesystem::temp_directory_path() / ("aerobat_exec_" + std::to_string(::getpid()) + ".log");
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) _exit(127);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    if (opt.max_file_bytes >= 0) {
      signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead
      const rlimit lim{static_cast<rlim_t>(opt.max_file_bytes), static_cast<rlim_t>(opt.max_file_bytes)};
      setrlimit(RLIMIT_FSIZE, &lim);
    }
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(AEROBAT_EXE));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(AEROBAT_EXE, argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (pid > 0 && wait4(pid, &status, 0, &usage) == pid) {
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.max_rss_kib = usage.ru_maxrss;
  }
  r.out = readFile(log);
  std::filesystem::remove(log);
  return r;
}
#endif

}  // namespace aerobat::apps::test
