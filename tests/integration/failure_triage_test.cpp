// Failure triage (issue #19 part 4) on small synthetic run folders and a hand-made world.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "aerobat/apps/failure_triage.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::apps {
namespace {

namespace fs = std::filesystem;

/// 40 m x 25 m at 0.1 m: a straight 3 m corridor (x 1-15, y 2-5), an L of 3 m corridors
/// (x 20-35 at y 2-5, then x 32-35 up to y 15) and a 12 m square room (x 5-17, y 10-22) with
/// a pillar near its north-east corner.
sim::World testWorld() {
  const int w = 400, h = 250;
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(w * h), 1);
  auto carve = [&](double x0, double y0, double x1, double y1) {
    for (int j = static_cast<int>(y0 * 10); j < static_cast<int>(y1 * 10); ++j) {
      for (int i = static_cast<int>(x0 * 10); i < static_cast<int>(x1 * 10); ++i) occ[static_cast<std::size_t>(j * w + i)] = 0;
    }
  };
  carve(1, 2, 15, 5);
  carve(20, 2, 35, 5);
  carve(32, 2, 35, 15);
  carve(5, 10, 17, 22);
  for (int j = 195; j < 203; ++j) {  // a 0.8 m pillar 1.8 m from the room's north-east corner
    for (int i = 150; i < 158; ++i) occ[static_cast<std::size_t>(j * w + i)] = 1;
  }
  return sim::World::fromOccupancy(w, h, 0.1, Eigen::Vector2d::Zero(), occ, 3.0);
}

struct RunFolder {
  std::string outcome = "collided";
  bool success = false;
  std::string estimator = "truth";
  double flight_time_s = 10.0;
  std::vector<Eigen::Vector3d> xy_err;  ///< true x, y and the position error per row
  std::vector<int> feasible;            ///< per planning cycle
  std::vector<std::string> events;
  Eigen::Vector2d goal = Eigen::Vector2d(30, 30);
  double z_last = 1.5;  ///< true z of the last row (1.5 m before it)
};

fs::path write(const std::string& name, const RunFolder& r) {
  const fs::path d = fs::path(::testing::TempDir()) / ("triage_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "summary.json") << "{\"outcome\":\"" << r.outcome << "\",\"success\":" << (r.success ? "true" : "false")
                                    << ",\"flight_time_s\":" << r.flight_time_s << ",\"estimation\":{\"estimator\":\""
                                    << r.estimator << "\"}}";
  std::ofstream(d / "run.json") << "{\"goal\":[" << r.goal.x() << "," << r.goal.y() << ",1.5],\"world\":\"none.yaml\"}";
  std::ofstream traj(d / "trajectory.csv");
  traj << "t,true_x,true_y,true_z,est_pos_err_m\n";
  for (std::size_t k = 0; k < r.xy_err.size(); ++k) {
    const double z = k + 1 == r.xy_err.size() ? r.z_last : 1.5;
    traj << 0.01 * static_cast<double>(k) << "," << r.xy_err[k].x() << "," << r.xy_err[k].y() << "," << z << ","
         << r.xy_err[k].z() << "\n";
  }
  std::ofstream plans(d / "plans.csv");
  plans << "t,seq,feasible,failure\n";
  for (std::size_t k = 0; k < r.feasible.size(); ++k) plans << 0.2 * static_cast<double>(k) << "," << k << "," << r.feasible[k] << ",\n";
  std::ofstream ev(d / "events.jsonl");
  for (const auto& e : r.events) ev << e << "\n";
  return d;
}

/// A straight flight along y = 3.5 from x = 3 to `x_end`.
std::vector<Eigen::Vector3d> along(double x_end, double y = 3.5, double err = 0.0) {
  std::vector<Eigen::Vector3d> v;
  for (double x = 3.0; x <= x_end + 1e-9; x += 0.05) v.emplace_back(x, y, err);
  return v;
}

TEST(FailureTriage, NamesEveryClassFromTheOutputs) {
  const sim::World world = testWorld();
  auto triage = [&](const std::string& name, const RunFolder& r, TriageOptions o = {}) {
    return triageRun(write(name, r), &world, o).failure;
  };
  RunFolder ok;
  ok.outcome = "reached";
  ok.success = true;
  ok.xy_err = along(10);
  EXPECT_EQ(triage("ok", ok), FailureClass::kNone);

  RunFolder timeout;
  timeout.outcome = "timeout";
  timeout.xy_err = along(10);
  timeout.feasible = {1, 1, 0, 0, 1, 0, 0, 0};  // three infeasible at the end: fewer than K = 5
  EXPECT_EQ(triage("timeout", timeout), FailureClass::kTimeout);
  timeout.feasible = {1, 1, 0, 0, 0, 0, 0, 0};  // six
  EXPECT_EQ(triage("stuck", timeout), FailureClass::kNoFeasiblePlan);
  TriageOptions k10;
  k10.infeasible_cycles = 10;
  EXPECT_EQ(triage("stuck_k10", timeout, k10), FailureClass::kTimeout);

  RunFolder crash_unplanned;
  crash_unplanned.xy_err = along(8.0, 2.35);
  crash_unplanned.feasible = {1, 0, 0, 0, 0, 0, 0};  // a collision is named by its place
  EXPECT_EQ(triage("crash_unplanned", crash_unplanned), FailureClass::kCollisionElsewhere);
  EXPECT_NE(triageRun(write("crash_unplanned", crash_unplanned), &world).detail.find("after 6 planning cycles"),
            std::string::npos);

  RunFolder straight;
  straight.xy_err = along(8.0, 2.35);  // ends against the corridor's south wall
  EXPECT_EQ(triage("straight", straight), FailureClass::kCollisionElsewhere);

  RunFolder corner;
  corner.xy_err = {{25, 3.5, 0}, {30, 3.5, 0}, {34.6, 3.5, 0}};  // into the L's outer corner wall
  EXPECT_EQ(triage("corner", corner), FailureClass::kCollisionCorner);

  RunFolder room;
  room.xy_err = {{11, 16, 0}, {11, 12, 0}, {11, 10.35, 0}};  // into the room's south wall, mid-side
  EXPECT_EQ(triage("room", room), FailureClass::kCollisionRoom);
  room.xy_err = {{11, 16, 0}, {16.6, 21.6, 0}};  // into the room's north-east corner, past the pillar
  EXPECT_EQ(triage("room_corner", room), FailureClass::kCollisionRoom);

  RunFolder past = straight;
  past.xy_err = along(14.65);  // on past the goal into the end wall
  past.goal = Eigen::Vector2d(13.0, 3.6);
  EXPECT_EQ(triage("past_goal", past), FailureClass::kCollisionPastGoal);

  // The ceiling (3 m) at the goal, mid-corridor: nearer to it than to either wall.
  RunFolder ceiling = past;
  ceiling.xy_err = along(13.0);
  ceiling.z_last = 2.72;
  const Triage up = triageRun(write("ceiling", ceiling), &world);
  EXPECT_EQ(up.failure, FailureClass::kCollisionFloorCeiling);
  EXPECT_NE(up.detail.find("ceiling"), std::string::npos) << up.detail;
  EXPECT_NE(up.detail.find("from the goal"), std::string::npos) << up.detail;
  RunFolder floor = straight;
  floor.z_last = 0.45;
  EXPECT_EQ(triage("floor_by_a_wall", floor), FailureClass::kCollisionElsewhere)
      << "0.35 m from the south wall, 0.45 m above the floor: the wall";
  floor.xy_err = along(8.0);  // mid-corridor, 1.5 m from both walls
  EXPECT_EQ(triage("floor", floor), FailureClass::kCollisionFloorCeiling);

  RunFolder drift = straight;
  drift.estimator = "ukf";
  drift.xy_err = along(8.0, 2.35, 1.6);
  EXPECT_EQ(triage("drift", drift), FailureClass::kEstimatorDivergence);
  drift.xy_err = along(8.0, 2.35, 0.1);
  EXPECT_EQ(triage("no_drift", drift), FailureClass::kCollisionElsewhere);
  drift.events = {R"({"t_s":9.0,"kind":"estimator_reset","task":"estimation","cycle":900,"value":0,"detail":"x"})"};
  EXPECT_EQ(triage("reset", drift), FailureClass::kEstimatorDivergence);
  drift.events = {R"({"t_s":2.0,"kind":"estimator_reset","task":"estimation","cycle":200,"value":0,"detail":"x"})"};
  EXPECT_EQ(triage("early_reset", drift), FailureClass::kCollisionElsewhere);

  RunFolder aborted;
  aborted.outcome = "aborted";
  EXPECT_EQ(triage("aborted", aborted), FailureClass::kAborted);
  EXPECT_STREQ(failureClassName(FailureClass::kCollisionCorner), "collision_corner");
  EXPECT_STREQ(failureClassName(FailureClass::kCollisionFloorCeiling), "collision_floor_ceiling");
}

TEST(FailureTriage, AFolderWithoutASummaryIsAnError) {
  const fs::path d = fs::path(::testing::TempDir()) / "triage_empty";
  fs::create_directories(d);
  EXPECT_THROW((void)triageRun(d), core::ConfigError);
}

}  // namespace
}  // namespace aerobat::apps
