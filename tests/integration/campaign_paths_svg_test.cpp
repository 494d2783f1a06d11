// DIR/<setting>.paths.svg of `aerobat campaign`: every run's flown path over the world's walls,
// reached blue, collided red with the collision point marked, others grey (#21 part 3).
#include "aerobat/apps/campaign_paths_svg.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

namespace fs = std::filesystem;

/// Occurrences of `needle` in `text`.
std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

/// The polylines of `svg` whose class is `path OUTCOME`, each as its full element text.
std::vector<std::string> paths(const std::string& svg, const std::string& outcome) {
  std::vector<std::string> out;
  const std::string key = "class=\"path " + outcome + "\"";
  for (auto at = svg.find(key); at != std::string::npos; at = svg.find(key, at + 1)) {
    const auto begin = svg.rfind("<polyline", at);
    out.push_back(svg.substr(begin, svg.find("/>", at) + 2 - begin));
  }
  return out;
}

fs::path runDir(const std::string& name, const std::string& trajectory, const std::string& events) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("campaign_paths_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "trajectory.csv") << trajectory;
  std::ofstream(dir / "events.jsonl") << events;
  return dir;
}

TEST(CampaignPaths, APathIsTheTruthColumnsThinnedAndACollisionIsWhereItsEventWas) {
  // Columns found by name; points closer than 5 cm to the last kept one are dropped (but the last).
  const std::string csv =
      "t,est_x,true_x,true_y\n0,9,0,0\n0.01,9,0.01,0\n0.1,9,0.1,0\n0.2,9,0.2,0\n0.3,9,0.3,0.1\n0.31,9,0.31,0."
      "1\n";
  const fs::path dir =
      runDir("collided", csv,
             "{\"t_s\":0.1,\"kind\":\"info\"}\n{\"t_s\":0.2,\"kind\":\"collision\",\"task\":\"sim\"}\n");
  const CampaignRunPath r = readCampaignRunPath(dir, 7, "collided");
  EXPECT_EQ(r.seed, 7U);
  ASSERT_EQ(r.flown.size(), 5U);  // 0, 0.1, 0.2, 0.3 and the last
  EXPECT_DOUBLE_EQ(r.flown[1].x(), 0.1);
  EXPECT_DOUBLE_EQ(r.flown.back().x(), 0.31);
  ASSERT_TRUE(r.collision.has_value());
  EXPECT_DOUBLE_EQ(r.collision->x(), 0.2);  // the truth sample at the collision event
  // Without a collision event: the last sample.
  const fs::path no_event = runDir("collided_no_event", csv, "");
  EXPECT_DOUBLE_EQ(readCampaignRunPath(no_event, 7, "collided").collision->x(), 0.31);
  // Not collided: no mark. No files (a run that crashed first): no path.
  EXPECT_FALSE(readCampaignRunPath(dir, 7, "timeout").collision.has_value());
  const CampaignRunPath none = readCampaignRunPath(fs::path(::testing::TempDir()) / "no_such_run", 8, "");
  EXPECT_TRUE(none.flown.empty());
  EXPECT_FALSE(none.collision.has_value());
}

TEST(CampaignPaths, ThePictureColoursEachRunByItsOutcome) {
  CampaignPathsPicture pic;
  pic.title = "t <&>";
  pic.walls.width = 10;
  pic.walls.height = 5;
  pic.walls.resolution = 1.0;
  pic.walls.cells.assign(50, 0);
  pic.walls.cells[0] = 2;
  const std::vector<Eigen::Vector2d> line{{1, 1}, {2, 1}, {3, 2}};
  pic.runs.push_back({1, "reached", line, std::nullopt});
  pic.runs.push_back({2, "collided", line, Eigen::Vector2d(3, 2)});
  pic.runs.push_back({3, "timeout", line, std::nullopt});
  pic.runs.push_back({4, "", {}, std::nullopt});  // no result: nothing to draw, counted as other
  const std::string svg = renderCampaignPathsSvg(pic);
  ASSERT_EQ(paths(svg, "reached").size(), 1U);
  EXPECT_NE(paths(svg, "reached")[0].find("stroke=\"#1f4e9c\""), std::string::npos);
  EXPECT_NE(paths(svg, "reached")[0].find("data-seed=\"1\""), std::string::npos);
  ASSERT_EQ(paths(svg, "collided").size(), 1U);
  EXPECT_NE(paths(svg, "collided")[0].find("stroke=\"#d62728\""), std::string::npos);
  ASSERT_EQ(paths(svg, "other").size(), 1U);
  EXPECT_NE(paths(svg, "other")[0].find("stroke=\"#9a9a9a\""), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"collision\" data-seed=\"2\""), 1U);
  EXPECT_EQ(count(svg, "class=\"collision\""), 1U);
  EXPECT_NE(svg.find("4 runs: 1 reached (blue), 1 collided (red, × where), 2 other"), std::string::npos);
  EXPECT_NE(svg.find("t &lt;&amp;&gt;"), std::string::npos);
  EXPECT_EQ(svg.rfind("</svg>\n"), svg.size() - 7);
}

#ifdef AEROBAT_EXE
// A tiny campaign: the truth estimator reaches the hallway's goal, dead reckoning on the IMU
// alone collides (seeds 1 and 2, about 11 s and 4 s of flight).
TEST(CampaignPaths, ACampaignWritesOnePictureWithEveryRunPerSetting) {
  const fs::path out = fs::path(::testing::TempDir()) / "campaign_paths";
  fs::remove_all(out);
  const test::ProcResult r =
      test::runExe("campaign " + (test::sourceDir() / "config/missions/hallway.yaml").string() +
                   " --runs 2 --jobs 2 --seed 1 --out " + out.string() + " --vary estimator=truth,imu");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string truth = test::readFile(out / "estimator-truth.paths.svg");
  const std::string imu = test::readFile(out / "estimator-imu.paths.svg");
  EXPECT_EQ(paths(truth, "reached").size(), 2U) << truth.substr(0, 400);
  EXPECT_EQ(count(truth, "class=\"path "), 2U);
  EXPECT_EQ(count(truth, "class=\"collision\""), 0U);
  EXPECT_EQ(paths(imu, "collided").size(), 2U) << imu.substr(0, 400);
  EXPECT_EQ(count(imu, "class=\"path "), 2U);
  EXPECT_EQ(count(imu, "class=\"collision\""), 2U);
  for (const auto& p : paths(truth, "reached")) EXPECT_NE(p.find("stroke=\"#1f4e9c\""), std::string::npos);
  for (const auto& p : paths(imu, "collided")) EXPECT_NE(p.find("stroke=\"#d62728\""), std::string::npos);
  // Every path has many points (flown for seconds, 5 cm apart at least).
  for (const auto& p : paths(truth, "reached")) EXPECT_GT(count(p, ","), 50U);
  for (const auto& p : paths(imu, "collided")) EXPECT_GT(count(p, ","), 20U);
  // The walls are drawn, and table.md and table.json point at the pictures.
  EXPECT_NE(truth.find("fill=\"#3a3a3a\""), std::string::npos);
  const std::string md = test::readFile(out / "table.md");
  EXPECT_NE(md.find("(estimator-truth.paths.svg)"), std::string::npos) << md;
  EXPECT_NE(md.find("(estimator-imu.paths.svg)"), std::string::npos) << md;
  EXPECT_NE(test::readFile(out / "table.json").find("\"paths_svg\":\"estimator-imu.paths.svg\""),
            std::string::npos);
}
#endif

}  // namespace
}  // namespace aerobat::apps
