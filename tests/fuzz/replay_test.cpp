// The replay test of one fuzz target (AEROBAT_FUZZ_TARGET, e.g. "mission"): every file of
// tests/fuzz/corpus/<target>/ (the seeds) and tests/fuzz/regressions/<target>/ (inputs that
// once crashed the target, kept after the fix) goes through the target's
// LLVMFuzzerTestOneInput in a normal build, so `make test` keeps every finding fixed. An
// input passes when the entry returns 0 without an exception; a crash or a trap fails the
// test binary (the input last printed to stderr is the one).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

/// The regular files of tests/fuzz/<kind>/<target>/, sorted (none when the folder is absent).
std::vector<fs::path> inputs(const std::string& kind) {
  std::vector<fs::path> files;
  const fs::path dir = aerobat::fuzz::sourceDir() / "tests" / "fuzz" / kind / AEROBAT_FUZZ_TARGET;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file()) files.push_back(fs::absolute(e.path()));
  }
  std::sort(files.begin(), files.end());
  return files;
}

void replay(const std::vector<fs::path>& files) {
  for (const auto& f : files) {
    std::fprintf(stderr, "replaying %s\n", f.string().c_str());
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_TRUE(in.good() || in.eof()) << f;
    int rc = -1;
    EXPECT_NO_THROW(rc = LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()))
        << f;
    EXPECT_EQ(rc, 0) << f;
  }
}

TEST(AEROBAT_FUZZ_SUITE, ReplaysEverySeedOfTheCorpus) {
  const auto files = inputs("corpus");
  ASSERT_FALSE(files.empty()) << "no seeds in tests/fuzz/corpus/" AEROBAT_FUZZ_TARGET;
  replay(files);
}

TEST(AEROBAT_FUZZ_SUITE, ReplaysEveryRegressionInput) {
  const auto files = inputs("regressions");
  if (files.empty()) GTEST_SKIP() << "no regression inputs for " AEROBAT_FUZZ_TARGET " (nothing was found)";
  replay(files);
}

}  // namespace
