#pragma once
/// \file run_header.hpp
/// run.json: what a run is, written into `--out DIR` before it flies, so that `aerobat
/// summarize` can rebuild summary.json from a run that died (DESIGN.md §5).

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/apps/cli.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/core/modes.hpp"

namespace aerobat::apps {

/// The run's identity and the figures a summary needs beyond the recorded rows.
struct RunHeader {
  std::string mission;
  unsigned long seed = 0;
  core::ClockKind clock = core::ClockKind::kLockstep;
  core::EstimatorKind estimator = core::EstimatorKind::kTruth;
  core::MapMode map = core::MapMode::kKnown;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  double goal_tolerance_m = 0.0;
  double time_limit_s = 0.0;
  std::filesystem::path world_path;  ///< absolute: the clearance is measured against it
  /// The injected faults as spelled (mission `faults`, then `--inject`); written only when any.
  std::vector<std::string> faults;
};

[[nodiscard]] RunHeader runHeaderOf(const Mission& mission, const RunArgs& args);

/// Write `dir`/run.json whole (AtomicFile). Throws std::runtime_error naming the file.
void writeRunHeader(const std::filesystem::path& dir, const RunHeader& h);

/// Read `path` (a run.json). Throws core::ConfigError naming the file and what is wrong.
[[nodiscard]] RunHeader readRunHeader(const std::filesystem::path& path);

}  // namespace aerobat::apps
