// PGM reading against hostile headers: a size is checked against the bytes present (and a
// maximum) before any pixel memory is allocated, and the error names the file.
#include "aerobat/sim/pgm.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include <gtest/gtest.h>

#include "aerobat/core/config.hpp"
#include "aerobat/sim/world.hpp"
#include "test_worlds.hpp"

namespace aerobat::sim {
namespace {

using testing::TempDir;

/// A world YAML next to `image` (written with `pgm_bytes`); returns the YAML path.
std::filesystem::path worldWithImage(const TempDir& dir, const std::string& image, const std::string& pgm_bytes) {
  dir.write(image, pgm_bytes);
  return dir.write("w.yaml", "image: " + image + "\nresolution: 0.1\norigin: [0, 0, 0]\nwall_height: 3\n");
}

/// How a child process that loaded a world ended.
enum ChildVerdict : int {
  kRefusedNamingTheImage = 0,
  kRefusedWithoutNamingIt = 1,
  kOtherException = 2,
  kLoaded = 3,
  kGrewTooMuch = 4,
};

struct ChildResult {
  int verdict = -1;
  long max_rss_kib = 0;
};

/// Load `yaml` in a forked child: its peak RSS (wait4) and how the load ended. `max_growth_kib`
/// bounds how much the load may add to the child's peak RSS.
ChildResult loadInChild(const std::filesystem::path& yaml, const std::string& image_name, long max_growth_kib) {
  const pid_t pid = fork();
  if (pid == 0) {
    rusage before{};
    getrusage(RUSAGE_SELF, &before);
    int verdict = kLoaded;
    try {
      (void)World::loadFile(yaml);
    } catch (const core::ConfigError& e) {
      verdict = std::string(e.what()).find(image_name) != std::string::npos ? kRefusedNamingTheImage
                                                                              : kRefusedWithoutNamingIt;
    } catch (...) {
      verdict = kOtherException;
    }
    rusage after{};
    getrusage(RUSAGE_SELF, &after);
    if (verdict == kRefusedNamingTheImage && after.ru_maxrss - before.ru_maxrss > max_growth_kib) verdict = kGrewTooMuch;
    _exit(verdict);
  }
  ChildResult r;
  int status = 0;
  rusage usage{};
  if (pid > 0 && wait4(pid, &status, 0, &usage) == pid && WIFEXITED(status)) {
    r.verdict = WEXITSTATUS(status);
    r.max_rss_kib = usage.ru_maxrss;
  }
  return r;
}

constexpr long kMaxPeakRssKib = 400 * 1024;  // the bound issue 20 sets for a refused world
constexpr long kRefusalGrowthKib = 16 * 1024;  // a refusal reads the header, never the raster

TEST(Pgm, AHugeDeclaredSizeIsRefusedNamingTheFileBeforeAllocating) {
  TempDir dir;
  const auto yaml = worldWithImage(dir, "huge.pgm", "P5\n100000 100000\n255\n");
  const ChildResult r = loadInChild(yaml, (dir.path() / "huge.pgm").string(), kRefusalGrowthKib);
  EXPECT_EQ(r.verdict, kRefusedNamingTheImage);
  EXPECT_LT(r.max_rss_kib, kMaxPeakRssKib);
  try {
    (void)World::loadFile(yaml);
    ADD_FAILURE() << "no error";
  } catch (const core::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("huge.pgm"), std::string::npos) << msg;
    EXPECT_NE(msg.find("64 Mpixel"), std::string::npos) << msg;
  }
}

TEST(Pgm, ShortPixelDataIsRefusedBeforeThePixelsAreAllocated) {
  TempDir dir;
  const std::string data(100, '\x80');
  struct Case {
    std::string name, bytes;
  };
  const Case cases[] = {
      {"a.pgm", "P5\n20000 20000\n255\n" + data},  // more pixels than allowed, 100 bytes of them
      {"b.pgm", "P5\n8000 8000\n255\n" + data},    // an allowed size, 100 bytes of it
      {"c.pgm", "P5\n8000 8000\n65535\n" + data},  // 16-bit samples
      {"d.pgm", "P2\n8000 8000\n255\n1 2 3 4 5\n"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const auto yaml = worldWithImage(dir, c.name, c.bytes);
    const ChildResult r = loadInChild(yaml, (dir.path() / c.name).string(), kRefusalGrowthKib);
    EXPECT_EQ(r.verdict, kRefusedNamingTheImage);
    EXPECT_LT(r.max_rss_kib, kMaxPeakRssKib);
  }
}

TEST(Pgm, TruncationErrorSaysWhatIsMissing) {
  const std::string msg = [] {
    try {
      (void)parsePgm("P5\n4 4\n255\n" + std::string(3, '\0'), "t.pgm");
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_EQ(msg, "t.pgm: truncated: 4x4 image needs 16 bytes of pixel data, file has 3");
}

TEST(Pgm, AFileLargerThanAnyWorldImageIsRefusedUnread) {
  TempDir dir;
  const auto path = dir.path() / "big.pgm";
  {
    std::ofstream f(path, std::ios::binary);
    f << "P5\n8 8\n255\n";
  }
  // A sparse file: its size is over the limit, without writing the bytes.
  std::filesystem::resize_file(path, kMaxPgmFileBytes + 1);
  try {
    (void)readPgm(path);
    ADD_FAILURE() << "no error";
  } catch (const core::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("256 MiB"), std::string::npos) << msg;
  }
}

TEST(Pgm, ImagesWithinTheLimitsStillLoad) {
  const PgmImage img = parsePgm("P2\n3 2\n9\n0 1 2\n3 4 9", "ok.pgm");
  EXPECT_EQ(img.width, 3);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.at(1, 2), 9);
  const PgmImage bin = parsePgm("P5\n2 1\n255\n\x01\x02", "ok.pgm");
  EXPECT_EQ(bin.at(0, 1), 2);
}

}  // namespace
}  // namespace aerobat::sim
