#pragma once
/// \file integration_support.hpp
/// What the whole-stack tests share: where the source tree is, the shipped hallway mission,
/// running the `aerobat` executable (AEROBAT_EXE, set by tests/integration/CMakeLists.txt) and
/// reading the files it leaves.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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
#endif

}  // namespace aerobat::apps::test
