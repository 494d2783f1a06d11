#pragma once
/// \file dds_sample_seeds.hpp
/// The seed corpus of the dds_sample fuzz target (corpus/dds_sample/): one sample of every
/// topic as the telemetry task fills it, encoded as a writer sends it, behind the topic byte.
/// make_dds_sample_seeds writes them; dds_sample_codec_test checks the shipped files are what
/// this encodes today (so they follow the IDL).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "dds_sample_codec.hpp"

namespace aerobat::fuzz {

/// (file name, bytes) of every seed.
inline std::vector<std::pair<std::string, std::string>> ddsSampleSeeds(const SampleCodec& codec) {
  using dds::TopicId;
  std::vector<std::pair<std::string, std::string>> seeds;
  auto add = [&](const std::string& name, TopicId id, const auto& sample) {
    seeds.emplace_back(name, std::string(1, static_cast<char>(id)) + codec.encode(id, sample));
  };
  const aerobat_msg_Header header{1'500'000'000, 2'000'000'000, 42};
  auto copy = [](char* dst, std::size_t n, const char* src) { std::memcpy(dst, src, std::min(std::strlen(src), n - 1)); };

  aerobat_msg_VehicleState truth{};
  truth.header = header;
  const double x[16] = {9.0, 4.0, 1.5, 0.1, 0.05, 0.0, 0.0, -0.02, 0.0, 0.4, 6.0, 0.1, -0.2, 0.01, 0.02, 0.0};
  std::memcpy(truth.x, x, sizeof x);
  truth.valid = true;
  truth.clearance_m = 1.25;
  truth.goal_distance_m = 31.5;
  add("truth.bin", TopicId::kTruth, truth);
  aerobat_msg_VehicleState estimate = truth;
  for (double& c : estimate.cov_diag) c = 1e-3;
  estimate.clearance_m = std::numeric_limits<double>::quiet_NaN();
  add("estimate.bin", TopicId::kEstimate, estimate);

  aerobat_msg_ControlInput control{};
  control.header = header;
  control.u[0] = 0.3, control.u[1] = -0.1, control.u[2] = 0.0, control.u[3] = 0.45;
  control.policy_seq = 7;
  add("control.bin", TopicId::kControl, control);

  aerobat_msg_Knot knots[3] = {};
  for (int k = 0; k < 3; ++k) {
    std::memcpy(knots[k].x, x, sizeof x);
    knots[k].x[0] += k;
    knots[k].u[3] = 0.45;
  }
  aerobat_msg_Trajectory plan{};
  plan.header = header;
  plan.plan_seq = 12;
  plan.t_start = 2'100'000'000;
  plan.h = 0.1;
  plan.feasible = true;
  plan.solve_ms = 4.2;
  plan.cycle_ms = 9.8;
  plan.knots._length = plan.knots._maximum = 3;
  plan.knots._buffer = knots;
  aerobat_msg_Point3 smoothed[4] = {{9.0, 4.0, 1.5}, {10.0, 4.1, 1.5}, {11.0, 4.3, 1.6}, {12.0, 4.6, 1.6}};
  plan.smoothed_path._length = plan.smoothed_path._maximum = 4;
  plan.smoothed_path._buffer = smoothed;
  add("trajectory.bin", TopicId::kTrajectory, plan);
  aerobat_msg_Trajectory infeasible = plan;
  infeasible.feasible = false;
  infeasible.knots = {};
  infeasible.smoothed_path = {};
  add("trajectory_infeasible.bin", TopicId::kTrajectory, infeasible);

  std::uint8_t cells[8 * 6];
  for (int i = 0; i < 8 * 6; ++i) cells[i] = static_cast<std::uint8_t>(i % 3);
  aerobat_msg_OccupancyGrid2D map{};
  map.header = header;
  map.map_seq = 3;
  map.width = 8;
  map.height = 6;
  map.resolution = 0.2;
  map.origin_x = -0.5;
  map.origin_y = 1.0;
  map.cells._length = map.cells._maximum = 8 * 6;
  map.cells._buffer = cells;
  add("map.bin", TopicId::kMap, map);

  aerobat_msg_GridCell group_cells[2][3] = {{{1, 2}, {1, 3}, {2, 3}}, {{5, 5}, {6, 5}, {7, 5}}};
  aerobat_msg_Frontier groups[2] = {};
  for (int g = 0; g < 2; ++g) {
    groups[g].mean_x = 1.0 + g;
    groups[g].mean_y = 2.0;
    groups[g].nearest_to_mean = group_cells[g][1];
    groups[g].cells._length = groups[g].cells._maximum = 3;
    groups[g].cells._buffer = group_cells[g];
  }
  aerobat_msg_Frontiers frontiers{};
  frontiers.header = header;
  frontiers.map_seq = 3;
  frontiers.groups._length = frontiers.groups._maximum = 2;
  frontiers.groups._buffer = groups;
  add("frontiers.bin", TopicId::kFrontiers, frontiers);

  const char* names[7] = {"sim", "estimation", "mapping", "planning", "control", "telemetry", "monitor"};
  aerobat_msg_TaskStat stats[7] = {};
  for (int i = 0; i < 7; ++i) {
    copy(stats[i].name, sizeof stats[i].name, names[i]);
    stats[i].rate_hz = 100.0;
    stats[i].deadline_ms = 10.0;
    stats[i].cycles = 1000 + static_cast<std::uint64_t>(i);
    stats[i].deadline_misses = static_cast<std::uint64_t>(i % 2);
    stats[i].exec_p50_us = 120.0;
    stats[i].exec_p99_us = 900.0;
    stats[i].exec_max_us = 2500.0;
    stats[i].jitter_p99_us = 40.0;
  }
  aerobat_msg_TaskStats task_stats{};
  task_stats.header = header;
  task_stats.tasks._length = task_stats.tasks._maximum = 7;
  task_stats.tasks._buffer = stats;
  add("task_stats.bin", TopicId::kTaskStats, task_stats);

  aerobat_msg_Event miss{};
  miss.header = header;
  miss.t_run = 3'250'000'000;
  copy(miss.kind, sizeof miss.kind, "deadline_miss");
  copy(miss.task, sizeof miss.task, "planning");
  miss.cycle = 16;
  miss.exec_ns = 230'000'000;
  miss.deadline_ns = 200'000'000;
  miss.value = 30.0;
  copy(miss.detail, sizeof miss.detail, "cycle 16 ended 30 ms after its deadline");
  add("event_deadline_miss.bin", TopicId::kEvents, miss);
  aerobat_msg_Event goal{};
  goal.header = header;
  goal.t_run = 21'000'000'000;
  copy(goal.kind, sizeof goal.kind, "goal");
  copy(goal.task, sizeof goal.task, "sim");
  copy(goal.detail, sizeof goal.detail, "reached the goal \xc3\xa0 0.31 m");  // UTF-8 in the detail
  add("event_goal.bin", TopicId::kEvents, goal);

  std::uint8_t pixels[8 * 6];
  for (int i = 0; i < 8 * 6; ++i) pixels[i] = static_cast<std::uint8_t>(i * 5);
  aerobat_msg_Image image{};
  image.header = header;
  image.width = 8;
  image.height = 6;
  copy(image.encoding, sizeof image.encoding, "mono8");
  image.fx = image.fy = 4.0;
  image.cx = 3.5;
  image.cy = 2.5;
  image.data._length = image.data._maximum = 8 * 6;
  image.data._buffer = pixels;
  add("camera.bin", TopicId::kCamera, image);
  return seeds;
}

}  // namespace aerobat::fuzz
