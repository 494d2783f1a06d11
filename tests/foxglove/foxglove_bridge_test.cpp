// FoxgloveBridge: which channel messages the DDS samples become, what is skipped, and the map's
// throttle, with hand-made samples (no DDS, no socket).
#include "aerobat/apps/foxglove_bridge.hpp"

#include <cstring>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace aerobat::apps::foxglove {
namespace {

using dds::TopicId;
using nlohmann::json;

/// A bridge whose clients read the channels in `wanted` (all of them by default).
struct Rig {
  explicit Rig(std::set<Channel> w = {}) : wanted(std::move(w)) {}
  std::set<Channel> wanted;
  FoxgloveBridge bridge{{.map_max_hz = 2.0}, [this](Channel c) { return wanted.empty() || wanted.contains(c); }};

  /// The messages made since the last call, as (channel, parsed JSON).
  std::vector<std::pair<Channel, json>> take() {
    std::vector<std::pair<Channel, json>> out;
    for (auto& m : bridge.take()) out.emplace_back(static_cast<Channel>(m.channel_id - 1), json::parse(m.payload));
    return out;
  }
};

std::size_t countOf(const std::vector<std::pair<Channel, json>>& ms, Channel c) {
  std::size_t n = 0;
  for (const auto& [ch, j] : ms) n += ch == c;
  return n;
}

aerobat_msg_VehicleState someState(std::int64_t t_ns) {
  aerobat_msg_VehicleState m{};
  m.header = {t_ns, t_ns + 1000, 1};
  m.x[0] = 3.0, m.x[1] = 4.0, m.x[2] = 1.5, m.x[5] = 0.5, m.x[10] = 6.0;
  for (double& c : m.cov_diag) c = 0.04;
  m.valid = true;
  m.clearance_m = 1.0;
  m.goal_distance_m = 10.0;
  return m;
}

TEST(FoxgloveBridge, AnEstimateGivesBothTransformsThePoseTheStateAndTheCovariance) {
  Rig rig;
  rig.bridge.onSample(TopicId::kEstimate, someState(2'000'000'123), 0);
  const auto ms = rig.take();
  ASSERT_EQ(ms.size(), 5u);
  EXPECT_EQ(countOf(ms, Channel::kTf), 2u);
  EXPECT_EQ(ms[0].second["parent_frame_id"], "world");
  EXPECT_EQ(ms[0].second["child_frame_id"], "base_link");
  EXPECT_EQ(ms[0].second["timestamp"]["sec"], 2);
  EXPECT_EQ(ms[0].second["timestamp"]["nsec"], 123);
  EXPECT_EQ(ms[1].second["child_frame_id"], "camera_left");
  EXPECT_EQ(countOf(ms, Channel::kEstimatePose), 1u);
  EXPECT_EQ(countOf(ms, Channel::kEstimateState), 1u);
  EXPECT_EQ(countOf(ms, Channel::kCovariance), 1u);
  EXPECT_NEAR(ms[4].second["sigma_position_m"]["x"].get<double>(), 0.2, 1e-12);

  rig.bridge.onSample(TopicId::kTruth, someState(1), 0);
  const auto truth = rig.take();
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[0].first, Channel::kTruthPose);
  EXPECT_EQ(truth[1].first, Channel::kTruthState);
  EXPECT_DOUBLE_EQ(truth[1].second["clearance_m"].get<double>(), 1.0);
}

TEST(FoxgloveBridge, TheStateIsDecimatedToItsRatePerTopicAndANewRunRestartsIt) {
  Rig rig({Channel::kEstimatePose, Channel::kTruthPose});
  for (int k = 0; k < 100; ++k) {  // 1 s of 100 Hz state
    rig.bridge.onSample(TopicId::kEstimate, someState(5'000'000'000 + k * 10'000'000LL), 0);
    rig.bridge.onSample(TopicId::kTruth, someState(5'000'000'000 + k * 10'000'000LL), 0);
  }
  auto ms = rig.take();
  EXPECT_EQ(countOf(ms, Channel::kEstimatePose), 25u);  // 25 Hz: every 4th
  EXPECT_EQ(countOf(ms, Channel::kTruthPose), 25u);
  EXPECT_EQ(rig.bridge.decimated(), 150u);
  rig.bridge.onSample(TopicId::kEstimate, someState(1'000'000), 0);  // earlier: another run
  EXPECT_EQ(countOf(rig.take(), Channel::kEstimatePose), 1u);
}

TEST(FoxgloveBridge, NothingIsEncodedForAChannelNobodyReads) {
  Rig rig({Channel::kEstimatePose});
  rig.bridge.onSample(TopicId::kEstimate, someState(5), 0);
  rig.bridge.onSample(TopicId::kTruth, someState(5), 0);
  const auto ms = rig.take();
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].first, Channel::kEstimatePose);
  EXPECT_EQ(rig.bridge.made(Channel::kTf), 0u);
}

TEST(FoxgloveBridge, ThePlanAndTheSmoothedPathAreLinesAndAnEmptyInfeasiblePlanLeavesTheLastOneDrawn) {
  Rig rig;
  aerobat_msg_Knot knots[3] = {};
  for (int k = 0; k < 3; ++k) knots[k].x[0] = k, knots[k].x[2] = 1.5;
  aerobat_msg_Point3 path[2] = {{0, 0, 1.5}, {2, 0.5, 1.5}};
  aerobat_msg_Trajectory plan{};
  plan.header = {10, 11, 1};
  plan.feasible = true;
  plan.knots = {3, 3, knots, false};
  plan.smoothed_path = {2, 2, path, false};
  rig.bridge.onSample(TopicId::kTrajectory, plan, 0);
  auto ms = rig.take();
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_EQ(ms[0].first, Channel::kTrajectory);
  EXPECT_EQ(ms[0].second["entities"][0]["lines"][0]["points"].size(), 3u);
  EXPECT_EQ(ms[1].first, Channel::kSmoothedPath);
  EXPECT_EQ(ms[1].second["entities"][0]["lines"][0]["points"][1]["x"], 2.0);

  aerobat_msg_Trajectory infeasible{};
  infeasible.header = {20, 21, 2};
  rig.bridge.onSample(TopicId::kTrajectory, infeasible, 0);
  EXPECT_TRUE(rig.take().empty());
}

TEST(FoxgloveBridge, TheMapIsThrottledToItsRateAndTheNewestIsSentWhenThePeriodEnds) {
  Rig rig;
  std::uint8_t cells_a[6] = {0, 1, 2, 1, 1, 1};
  std::uint8_t cells_b[6] = {2, 2, 2, 1, 1, 1};
  aerobat_msg_OccupancyGrid2D map{};
  map.header = {100, 101, 1};
  map.width = 3;
  map.height = 2;
  map.resolution = 0.5;
  map.origin_x = -1.0;
  map.cells = {6, 6, cells_a, false};
  const core::TimeNs t0 = 1'000'000'000;
  rig.bridge.onSample(TopicId::kMap, map, t0);
  auto ms = rig.take();
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].first, Channel::kMap);
  EXPECT_EQ(ms[0].second["column_count"], 3);

  // A second map inside the 0.5 s period (2 Hz here) is held, then sent (the newest) when it ends.
  map.header.t_sample = 200;
  map.cells._buffer = cells_b;
  rig.bridge.onSample(TopicId::kMap, map, t0 + 100'000'000);
  EXPECT_TRUE(rig.take().empty());
  rig.bridge.flush(t0 + 400'000'000);
  EXPECT_TRUE(rig.take().empty());
  rig.bridge.flush(t0 + 500'000'000);
  ms = rig.take();
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].second["timestamp"]["nsec"], 200);
  rig.bridge.flush(t0 + 2'000'000'000);
  EXPECT_TRUE(rig.take().empty()) << "nothing new to send";
}

TEST(FoxgloveBridge, FrontiersWaitForAMapAndTheirCellsLandOnItsGrid) {
  Rig rig;
  aerobat_msg_GridCell cells[2] = {{0, 0}, {2, 1}};
  aerobat_msg_Frontier group{};
  group.mean_x = 0.5;
  group.mean_y = 0.25;
  group.cells = {2, 2, cells, false};
  aerobat_msg_Frontiers f{};
  f.header = {300, 301, 1};
  f.groups = {1, 1, &group, false};
  rig.bridge.onSample(TopicId::kFrontiers, f, 0);
  EXPECT_TRUE(rig.take().empty()) << "no map yet: no grid to place the cells on";

  std::uint8_t grid_cells[6] = {};
  aerobat_msg_OccupancyGrid2D map{};
  map.width = 3;
  map.height = 2;
  map.resolution = 0.5;
  map.origin_x = -1.0;
  map.origin_y = 2.0;
  map.cells = {6, 6, grid_cells, false};
  rig.bridge.onSample(TopicId::kMap, map, 0);
  const auto ms = rig.take();
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_EQ(ms[1].first, Channel::kFrontiers);
  const auto& cubes = ms[1].second["entities"][0]["cubes"];
  ASSERT_EQ(cubes.size(), 2u);
  EXPECT_DOUBLE_EQ(cubes[1]["pose"]["position"]["x"].get<double>(), -1.0 + 2.5 * 0.5);
  EXPECT_DOUBLE_EQ(cubes[1]["pose"]["position"]["y"].get<double>(), 2.0 + 1.5 * 0.5);
}

TEST(FoxgloveBridge, AnImageBecomesAJpegAndOneWhoseSizeDisagreesIsSkipped) {
  Rig rig;
  std::uint8_t pixels[16 * 8];
  for (int i = 0; i < 16 * 8; ++i) pixels[i] = static_cast<std::uint8_t>(i);
  aerobat_msg_Image img{};
  img.header = {400, 401, 1};
  img.width = 16;
  img.height = 8;
  std::strcpy(img.encoding, "mono8");
  img.data = {16 * 8, 16 * 8, pixels, false};
  rig.bridge.onSample(TopicId::kCamera, img, 0);
  const auto ms = rig.take();
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].second["format"], "jpeg");
  EXPECT_EQ(ms[0].second["frame_id"], "camera_left");
  EXPECT_EQ(ms[0].second["data"].get<std::string>().substr(0, 4), "/9j/");  // FF D8 FF in base64

  img.height = 9;
  rig.bridge.onSample(TopicId::kCamera, img, 0);
  std::strcpy(img.encoding, "rgb8");
  img.height = 8;
  rig.bridge.onSample(TopicId::kCamera, img, 0);
  EXPECT_TRUE(rig.take().empty());
  EXPECT_EQ(rig.bridge.skipped(), 2u);
}

TEST(FoxgloveBridge, TaskStatsAndEvents) {
  Rig rig;
  aerobat_msg_TaskStat stat{};
  std::strcpy(stat.name, "planning");
  stat.exec_p99_us = 25'000.0;
  aerobat_msg_TaskStats s{};
  s.header = {500, 501, 1};
  s.tasks = {1, 1, &stat, false};
  rig.bridge.onSample(TopicId::kTaskStats, s, 0);
  aerobat_msg_Event e{};
  e.header = {600, 601, 1};
  std::strcpy(e.kind, "collision");
  std::strcpy(e.task, "sim");
  std::memset(e.detail, 'x', sizeof e.detail);  // no NUL: read up to the bound
  rig.bridge.onSample(TopicId::kEvents, e, 0);
  const auto ms = rig.take();
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_DOUBLE_EQ(ms[0].second["tasks"]["planning"]["exec_p99_ms"].get<double>(), 25.0);
  EXPECT_EQ(ms[1].first, Channel::kEvents);
  EXPECT_EQ(ms[1].second["name"], "sim");
  EXPECT_EQ(ms[1].second["level"], 4);  // ERROR
  EXPECT_NE(ms[1].second["message"].get<std::string>().find(std::string(sizeof e.detail, 'x')), std::string::npos);
}

}  // namespace
}  // namespace aerobat::apps::foxglove
