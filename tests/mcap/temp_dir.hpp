#pragma once
/// \file temp_dir.hpp
/// tempFile(): a path in a per-process scratch directory that is removed when the test binary
/// ends (a GoogleTest environment), so test runs leave nothing behind in the temp directory.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace aerobat::mcap::test {

inline std::filesystem::path tempDir() {
  return std::filesystem::temp_directory_path() / ("aerobat_mcap_test_" + std::to_string(::getpid()));
}

/// Removes tempDir() after the last test.
class TempDirCleanup : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(tempDir()); }
};

inline ::testing::Environment* const kTempDirCleanup =
    ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

inline std::filesystem::path tempFile(const std::string& name) {
  std::filesystem::create_directories(tempDir());
  return tempDir() / name;
}

}  // namespace aerobat::mcap::test
