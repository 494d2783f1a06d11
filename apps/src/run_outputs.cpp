#include "aerobat/apps/run_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "aerobat/apps/atomic_file.hpp"
#include "aerobat/apps/json_text.hpp"
#include "aerobat/apps/report_svg.hpp"
#include "aerobat/apps/svg_map.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/core/rotation.hpp"
#include "aerobat/core/stats.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mapping/octree_binary.hpp"

namespace aerobat::apps {

namespace {

/// Truth sample at or just before t (the logs share the sim's time stamps).
const TruthSample* truthAt(const std::vector<TruthSample>& truth, core::TimeNs t) {
  auto it = std::upper_bound(truth.begin(), truth.end(), t,
                             [](core::TimeNs v, const TruthSample& s) { return v < s.header.t_sample_ns; });
  if (it == truth.begin()) return nullptr;
  return &*(it - 1);
}

void writeTimingCsv(std::ostream& f, const RunSummary& s) {
  f << "task,rate_hz,deadline_ms,cycles,deadline_misses,overruns,exec_p50_us,exec_p99_us,exec_max_us,"
       "jitter_p99_us,bucket_lo_us,bucket_hi_us,count\n";
  for (std::size_t i = 0; i < s.tasks.size(); ++i) {
    const auto& t = s.tasks[i];
    const std::string head = t.name + "," + std::to_string(t.rate_hz) + "," + std::to_string(t.deadline_ms) + "," +
                             std::to_string(t.cycles) + "," + std::to_string(t.deadline_misses) + "," +
                             std::to_string(t.overruns) + "," + std::to_string(t.exec_p50_us) + "," +
                             std::to_string(t.exec_p99_us) + "," + std::to_string(t.exec_max_us) + "," +
                             std::to_string(t.jitter_p99_us);
    if (i >= s.histograms.size() || s.histograms[i].empty()) {
      f << head << ",,,\n";
      continue;
    }
    for (const auto& b : s.histograms[i]) f << head << "," << b.lo_us << "," << b.hi_us << "," << b.count << "\n";
  }
}

/// map.bt: the observed OcTree itself (map: observed); for a known map, the map the planner used
/// as an OctoMap: the surface of the occupied regions (occupied cells next to a non-occupied
/// one) extruded to the wall height. Solid interiors are left out: no sensor sees them, and
/// they would make the tree millions of nodes (seconds per run).
void writeMapBt(std::ostream& f, const Mission& mission, const FlightLog& log) {
  if (log.observed_tree) {
    (void)log.observed_tree->writeBinary(f);  // a failed stream is the caller's to report
    return;
  }
  const double res = mission.world->resolution();
  octomap::OcTree tree(res);
  const double h = mission.world->wallHeight();
  const auto addColumn = [&](double x, double y) {
    for (double z = 0.5 * res; z < h; z += res) {
      tree.updateNode(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), true,
                      true);
    }
  };
  if (log.map) {
    const auto& g = log.map->grid();
    for (int r = 0; r < g.height(); ++r) {
      for (int c = 0; c < g.width(); ++c) {
        if (g.at(c, r) != mapping::CellState::kOccupied) continue;
        const bool surface = c == 0 || r == 0 || c + 1 == g.width() || r + 1 == g.height() ||
                             g.at(c - 1, r) != mapping::CellState::kOccupied ||
                             g.at(c + 1, r) != mapping::CellState::kOccupied ||
                             g.at(c, r - 1) != mapping::CellState::kOccupied ||
                             g.at(c, r + 1) != mapping::CellState::kOccupied;
        if (surface) {
          const Eigen::Vector2d w = g.cellCenter(c, r);
          addColumn(w.x(), w.y());
        }
      }
    }
  }
  tree.updateInnerOccupancy();
  // What OcTree::writeBinary writes, without its print on stderr.
  tree.toMaxLikelihood();
  tree.prune();
  (void)mapping::writeOcTreeBinary(tree, f);
}

ReportData reportData(const Mission& mission, const FlightLog& log, const RunSummary& s) {
  ReportData d;
  d.title = "aerobat — " + s.mission + " (seed " + std::to_string(s.seed) + ", " + std::string(core::name(s.clock)) + ")";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "outcome %s, flight %.2f s, goal distance %.2f m, min clearance %.2f m",
                std::string(core::name(s.outcome)).c_str(), s.flight_time_s, s.goal_distance_m, s.min_clearance_m);
  d.notes.emplace_back(buf);
  std::snprintf(buf, sizeof(buf), "sensor %s, map %s, estimator %s; plans %lld (feasible %lld), solve p50 %.1f ms",
                std::string(core::name(mission.sensor)).c_str(), std::string(core::name(mission.map)).c_str(),
                std::string(core::name(mission.estimator)).c_str(), s.solves, s.feasible,
                s.solve_p50_ms);
  d.notes.emplace_back(buf);
  if (mission.estimator != core::EstimatorKind::kTruth) {
    std::snprintf(buf, sizeof(buf), "estimation: position RMSE %.3f m, final error %.3f m, divergences %llu",
                  s.position_rmse_m, s.final_position_error_m, static_cast<unsigned long long>(s.divergences));
    d.notes.emplace_back(buf);
  }
  d.true_walls = wallGrid(*mission.world);
  for (const auto& t : log.truth) d.flown.emplace_back(t.x[0], t.x[1]);
  if (mission.estimator != core::EstimatorKind::kTruth) {
    for (const auto& e : log.estimates) d.estimated.emplace_back(e.x[0], e.x[1]);
    bool have_cov = false;
    for (const auto& e : log.estimates) have_cov = have_cov || e.cov_diag.tail<3>().sum() > 0.0;
    for (const auto& e : log.estimates) {
      if (const TruthSample* t = truthAt(log.truth, e.header.t_sample_ns)) {
        d.position_error.emplace_back(core::nsToSeconds(e.header.t_sample_ns),
                                      (e.x.head<3>() - t->x.head<3>()).norm());
        // 3 sigma of the error's norm taken as 3 sqrt(trace P_pos) (the RMS bound of the 3-vector).
        if (have_cov) d.position_3sigma_m.push_back(3.0 * std::sqrt(std::max(0.0, e.cov_diag.tail<3>().sum())));
      }
    }
    d.estimator = std::string(core::name(mission.estimator));
  }
  std::uint64_t frames = 0;
  for (const auto& e : log.estimates) {
    if (e.frames == frames) continue;
    frames = e.frames;
    d.visibility.emplace_back(core::nsToSeconds(e.header.t_sample_ns), e.visibility);
  }
  const std::size_t keep = 12;  // the last few plans' paths, so the picture stays legible
  for (std::size_t i = 0; i < log.plans.size(); ++i) {
    const auto& pr = *log.plans[i];
    if (!pr.trajectory.empty()) {
      std::vector<Eigen::Vector2d> pts;
      for (const auto& x : pr.trajectory.x) pts.emplace_back(x[0], x[1]);
      d.planned.push_back(std::move(pts));
    }
    if (i + keep >= log.plans.size()) {
      std::vector<Eigen::Vector2d> rrt, sm;
      for (const auto& p : pr.rrt_path) rrt.emplace_back(p.x(), p.y());
      for (const auto& p : pr.smoothed_path) sm.emplace_back(p.x(), p.y());
      d.rrt_paths.push_back(std::move(rrt));
      d.smoothed_paths.push_back(std::move(sm));
    }
  }
  if (mission.map == core::MapMode::kObserved && log.map && !log.map->grid().empty()) {
    // Observed cells and the frontiers of the final map, searched from the final position.
    const mapping::OccupancyGrid2D& g = log.map->grid();
    d.observed.width = g.width();
    d.observed.height = g.height();
    d.observed.resolution = g.resolution();
    d.observed.origin_x = g.origin().x();
    d.observed.origin_y = g.origin().y();
    d.observed.cells.reserve(g.cells().size());
    for (const mapping::CellState c : g.cells()) d.observed.cells.push_back(static_cast<std::uint8_t>(c));
    const Eigen::Vector2d p_end = log.truth.empty() ? mission.start.position_W.head<2>()
                                                    : Eigen::Vector2d(log.truth.back().x[0], log.truth.back().x[1]);
    mapping::FrontierSearch search(mission.mapping.frontier);
    const mapping::FrontierSet f = search.find(g, p_end);
    for (const auto& group : f.groups) {
      for (const auto& c : group.cells) d.frontier_cells.push_back(g.cellCenter(c));
    }
  }
  d.start = mission.start.position_W.head<2>();
  d.goal = mission.goal.position_W.head<2>();
  d.goal_tolerance_m = mission.goal.tolerance_m;
  if (s.outcome == core::Outcome::kCollided) d.collisions.emplace_back(s.collision_p_W.head<2>());
  for (std::size_t i = 0; i < s.tasks.size(); ++i) {
    const auto& t = s.tasks[i];
    TaskTiming tt;
    tt.name = t.name;
    tt.deadline_us = t.deadline_ms * 1000.0;
    tt.p50_us = t.exec_p50_us;
    tt.p99_us = t.exec_p99_us;
    tt.max_us = t.exec_max_us;
    tt.cycles = t.cycles;
    tt.misses = t.deadline_misses;
    if (i < s.histograms.size()) tt.histogram = s.histograms[i];
    d.tasks.push_back(std::move(tt));
  }
  return d;
}

}  // namespace

void summariseLog(const FlightLog& log, RunSummary& s) {
  double sq = 0.0, err_sum = 0.0, trace_sum = 0.0, nees_p = 0.0, nees_a = 0.0;
  std::size_t n = 0, n_cov = 0;
  for (const auto& e : log.estimates) {
    if (const TruthSample* t = truthAt(log.truth, e.header.t_sample_ns)) {
      const Eigen::Vector3d dp = t->x.head<3>() - e.x.head<3>();
      sq += dp.squaredNorm();
      err_sum += dp.norm();
      ++n;
      trace_sum += e.cov_position.trace();
      // NEES from the full blocks; the attitude error is the world-frame rotation error
      // R_true = exp(δθ) R_est (the NavState convention).
      const Eigen::LDLT<Eigen::Matrix3d> Pp(e.cov_position), Pa(e.cov_attitude);
      if (e.cov_position.trace() > 0.0 && Pp.info() == Eigen::Success && Pp.isPositive() &&
          e.cov_attitude.trace() > 0.0 && Pa.info() == Eigen::Success && Pa.isPositive()) {
        const Eigen::Matrix3d R_true = core::eulerToRotation<double>(Eigen::Vector3d(t->x.segment<3>(core::sx::kEuler)));
        const Eigen::Matrix3d R_est = core::eulerToRotation<double>(Eigen::Vector3d(e.x.segment<3>(core::sx::kEuler)));
        const Eigen::Vector3d da = core::so3::log<double>(Eigen::Matrix3d(R_true * R_est.transpose()));
        nees_p += dp.dot(Pp.solve(dp)) / 3.0;
        nees_a += da.dot(Pa.solve(da)) / 3.0;
        ++n_cov;
      }
    }
  }
  s.position_rmse_m = n ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
  s.position_error_mean_m = n ? err_sum / static_cast<double>(n) : 0.0;
  s.position_cov_trace_mean_m2 = n ? trace_sum / static_cast<double>(n) : 0.0;
  s.nees_position_per_dof = n_cov ? nees_p / static_cast<double>(n_cov) : 0.0;
  s.nees_attitude_per_dof = n_cov ? nees_a / static_cast<double>(n_cov) : 0.0;
  if (!log.estimates.empty()) {
    const EstimateMsg& last = log.estimates.back();
    s.position_cov_trace_final_m2 = last.cov_position.trace();
    s.perception_frames = last.frames;
    if (last.frames > 0) {
      s.visibility_mean = last.visibility_sum / static_cast<double>(last.frames);
      s.features_tracked_mean = last.features_sum / static_cast<double>(last.frames);
    }
  }
  if (!log.estimates.empty() && !log.truth.empty()) {
    const auto& e = log.estimates.back();
    if (const TruthSample* t = truthAt(log.truth, e.header.t_sample_ns)) {
      s.final_position_error_m = (e.x.head<3>() - t->x.head<3>()).norm();
    }
  }
  std::vector<double> solve, cycle;
  double plan_vis = 0.0;
  for (const auto& p : log.plans) {
    ++s.solves;
    if (p->feasible) {
      ++s.feasible;
      plan_vis += p->visibility;
    }
    solve.push_back(p->solve_ms);
    cycle.push_back(p->cycle_ms);
  }
  s.plan_visibility_mean = s.feasible > 0 ? plan_vis / static_cast<double>(s.feasible) : 0.0;
  s.solve_p50_ms = core::percentile(solve, 0.5);
  s.solve_p99_ms = core::percentile(solve, 0.99);
  s.cycle_p99_ms = core::percentile(cycle, 0.99);
  s.dropped_logs = log.dropped_logs;
}

std::string summaryJson(const RunSummary& s) {
  Json j{{"mission", s.mission},
         {"seed", static_cast<unsigned long long>(s.seed)},
         {"clock", std::string(core::name(s.clock))},
         {"exec_time", s.clock == core::ClockKind::kRealtime ? "wall" : (s.exec_time_measured ? "measured" : "injected")},
         {"outcome", std::string(core::name(s.outcome))},
         {"success", s.success},
         {"goal_distance_m", s.goal_distance_m},
         {"flight_time_s", s.flight_time_s},
         {"min_clearance_m", s.min_clearance_m}};
  j["estimation"] = Json{{"estimator", std::string(core::name(s.estimator))},
                         {"position_rmse_m", s.position_rmse_m},
                         {"final_position_error_m", s.final_position_error_m},
                         {"divergences", static_cast<unsigned long long>(s.divergences)},
                         {"frames_dropped", static_cast<unsigned long long>(s.frames_dropped)},
                         {"position_error_mean_m", s.position_error_mean_m},
                         {"position_cov_trace_mean_m2", s.position_cov_trace_mean_m2},
                         {"position_cov_trace_final_m2", s.position_cov_trace_final_m2},
                         {"nees_position_per_dof", s.nees_position_per_dof},
                         {"nees_attitude_per_dof", s.nees_attitude_per_dof}};
  j["perception"] = Json{{"frames", static_cast<unsigned long long>(s.perception_frames)},
                         {"visibility_mean", s.visibility_mean},
                         {"features_tracked_mean", s.features_tracked_mean}};
  j["planner"] = Json{{"solves", s.solves},
                      {"feasible", s.feasible},
                      {"solve_p50_ms", s.solve_p50_ms},
                      {"solve_p99_ms", s.solve_p99_ms},
                      {"cycle_p99_ms", s.cycle_p99_ms},
                      {"plan_visibility_mean", s.plan_visibility_mean}};
  if (s.observed_map) {
    j["mapping"] = Json{{"updates", s.map_updates},
                        {"update_p50_ms", s.map_update_p50_ms},
                        {"update_p99_ms", s.map_update_p99_ms}};
  }
  j["tasks"] = Json::object();
  for (const auto& t : s.tasks) j["tasks"][t.name] = Json::parse(middleware::toJson(t));
  j["dds"] = s.dds_active;
  j["dropped_log_records"] = static_cast<unsigned long long>(s.dropped_logs);
  j["setup"] = s.setup_report;
  return jsonText(j) + "\n";
}

void prepareOutputDir(const std::filesystem::path& dir) {
  const std::string what = "--out " + dir.string();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw core::ConfigError(what + ": cannot create the directory (" + ec.message() + ")");
  if (!std::filesystem::is_directory(dir, ec)) throw core::ConfigError(what + ": not a directory");
  try {
    const AtomicFile probe(dir / "summary.json");  // created and removed, as an output would be
  } catch (const std::exception& e) {
    throw core::ConfigError(what + ": not writable (" + e.what() + ")");
  }
}

void writeRunOutputs(const std::filesystem::path& dir, const Mission& mission, const FlightLog& log,
                     const RunSummary& summary) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  // Each file whole or not at all; a failed one does not keep the others from being written.
  std::string failures;
  const auto write = [&](const char* name, const auto& fill) {
    try {
      AtomicFile f(dir / name);
      f.stream().precision(9);
      fill(f.stream());
      if (!f.stream()) throw std::runtime_error("cannot write " + (dir / name).string() + ": cannot format it");
      f.commit();
    } catch (const std::exception& e) {
      failures += (failures.empty() ? "" : "; ") + std::string(e.what());
    }
  };
  write("summary.json", [&](std::ostream& f) { f << summaryJson(summary); });
  write("timing.csv", [&](std::ostream& f) { writeTimingCsv(f, summary); });
  write("map.bt", [&](std::ostream& f) {
    f.precision(6);  // the stream default, which OctoMap's own writer uses for the resolution
    writeMapBt(f, mission, log);
  });
  write("report.svg", [&](std::ostream& f) { f << renderReportSvg(reportData(mission, log, summary)); });
  if (!failures.empty()) throw std::runtime_error(failures);
}

void printSummaryTable(const RunSummary& s) {
  std::printf("\n%s: %s after %.2f s (goal distance %.2f m, min clearance %.2f m)\n", s.mission.c_str(),
              std::string(core::name(s.outcome)).c_str(), s.flight_time_s, s.goal_distance_m, s.min_clearance_m);
  if (s.solves > 0) {
    std::printf("planner: %lld solves, %lld feasible, solve p50 %.2f ms p99 %.2f ms\n", s.solves, s.feasible,
                s.solve_p50_ms, s.solve_p99_ms);
  }
  if (s.estimator != core::EstimatorKind::kTruth) {
    std::printf("estimation (%s): position RMSE %.3f m, final error %.3f m, divergences %llu\n",
                std::string(core::name(s.estimator)).c_str(),
                s.position_rmse_m, s.final_position_error_m, static_cast<unsigned long long>(s.divergences));
  }
  std::printf("%-11s %8s %9s %8s %7s %8s %10s %10s %10s %10s\n", "task", "rate_hz", "deadline", "cycles", "misses",
              "overruns", "p50_us", "p99_us", "max_us", "jit99_us");
  for (const auto& t : s.tasks) {
    std::printf("%-11s %8.1f %7.1fms %8llu %7llu %8llu %10.1f %10.1f %10.1f %10.1f\n", t.name.c_str(), t.rate_hz,
                t.deadline_ms, static_cast<unsigned long long>(t.cycles),
                static_cast<unsigned long long>(t.deadline_misses), static_cast<unsigned long long>(t.overruns),
                t.exec_p50_us, t.exec_p99_us, t.exec_max_us, t.jitter_p99_us);
  }
  if (s.dropped_logs > 0) {
    std::printf("warning: %llu log records dropped (full queues)\n", static_cast<unsigned long long>(s.dropped_logs));
  }
}

}  // namespace aerobat::apps
