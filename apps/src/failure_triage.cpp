#include "aerobat/apps/failure_triage.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "aerobat/core/config.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::apps {
namespace {

using core::ConfigError;
namespace fs = std::filesystem;

nlohmann::json readJson(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw ConfigError("triage: cannot read " + p.string());
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError("triage: " + p.string() + " is not JSON (" + e.what() + ")");
  }
}

/// A CSV file as its header's column indices and rows of numbers (non-numbers read as NaN).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::optional<std::size_t> column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? std::nullopt : std::optional<std::size_t>(static_cast<std::size_t>(it - header.begin()));
  }
};

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  return cells;
}

Csv readCsv(const fs::path& p, bool required) {
  Csv csv;
  std::ifstream f(p);
  if (!f) {
    if (required) throw ConfigError("triage: cannot read " + p.string());
    return csv;
  }
  std::string line;
  if (!std::getline(f, line)) return csv;
  csv.header = splitCells(line);
  while (std::getline(f, line)) {
    std::vector<double> row;
    for (const auto& c : splitCells(line)) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      row.push_back(end != c.c_str() && *end == '\0' ? v : std::numeric_limits<double>::quiet_NaN());
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

double cell(const Csv& csv, std::size_t row, const std::string& name) {
  const auto c = csv.column(name);
  if (!c || *c >= csv.rows[row].size()) return std::numeric_limits<double>::quiet_NaN();
  return csv.rows[row][*c];
}

/// Times of estimator resets in events.jsonl.
std::vector<double> resetTimes(const fs::path& events) {
  std::vector<double> out;
  std::ifstream f(events);
  for (std::string line; std::getline(f, line);) {
    if (line.find("\"estimator_reset\"") == std::string::npos) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      if (j.value("kind", "") == "estimator_reset") out.push_back(j.value("t_s", 0.0));
    } catch (const nlohmann::json::exception&) {
      // a torn last line of a killed run: skip it
    }
  }
  return out;
}

/// Infeasible planning cycles at the end of plans.csv (the run of them the flight ended in).
int trailingInfeasible(const Csv& plans) {
  int n = 0;
  for (auto k = plans.rows.size(); k-- > 0;) {
    const double feasible = cell(plans, k, "feasible");
    if (feasible != 0.0) break;
    ++n;
  }
  return n;
}

/// Is there open space wider than a corridor near `p`? On a window of the grid around it,
/// small free-standing obstacles (pillars: occupied components under pillar_max_m2 that do not
/// touch the window's edge) count as free, then the distance transform must exceed
/// room_half_width_m somewhere within room_probe_m of p.
bool widerThanCorridor(const sim::World& w, const Eigen::Vector2d& p, const TriageOptions& o) {
  const double res = w.resolution();
  const int half = static_cast<int>(std::ceil((o.room_probe_m + o.room_half_width_m + 1.0) / res));
  const int cx = w.cellX(p.x()), cy = w.cellY(p.y());
  const int n = 2 * half + 1;
  cv::Mat occupied(n, n, CV_8UC1);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) occupied.at<std::uint8_t>(j, i) = w.cellOccupied(cx - half + i, cy - half + j) ? 255 : 0;
  }
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(occupied, labels, stats, centroids, 8, CV_32S);
  const double pillar_cells = o.pillar_max_m2 / (res * res);
  std::vector<bool> pillar(static_cast<std::size_t>(count), false);
  for (int c = 1; c < count; ++c) {
    const int x = stats.at<int>(c, cv::CC_STAT_LEFT), y = stats.at<int>(c, cv::CC_STAT_TOP);
    const int bw = stats.at<int>(c, cv::CC_STAT_WIDTH), bh = stats.at<int>(c, cv::CC_STAT_HEIGHT);
    const bool inside = x > 0 && y > 0 && x + bw < n && y + bh < n;
    pillar[static_cast<std::size_t>(c)] = inside && stats.at<int>(c, cv::CC_STAT_AREA) < pillar_cells;
  }
  cv::Mat free_mask(n, n, CV_8UC1);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int c = labels.at<int>(j, i);
      free_mask.at<std::uint8_t>(j, i) = (c == 0 || pillar[static_cast<std::size_t>(c)]) ? 255 : 0;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const int probe = static_cast<int>(std::floor(o.room_probe_m / res));
  for (int dj = -probe; dj <= probe; ++dj) {
    for (int di = -probe; di <= probe; ++di) {
      if (di * di + dj * dj > probe * probe) continue;
      if (dist.at<float>(half + dj, half + di) * res > o.room_half_width_m) return true;
    }
  }
  return false;
}

bool nearCorner(const sim::World& w, const Eigen::Vector2d& p, const TriageOptions& o) {
  std::vector<Eigen::Vector2d> normals;
  for (int k = 0; k < 72; ++k) {
    const auto hit = w.raycast2D(p, k * (2.0 * M_PI / 72.0), o.corner_radius_m);
    if (hit.hit) normals.push_back(hit.normal_W);
  }
  const double sin30 = 0.5;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    for (std::size_t j = i + 1; j < normals.size(); ++j) {
      const double cross = normals[i].x() * normals[j].y() - normals[i].y() * normals[j].x();
      if (std::abs(cross) > sin30) return true;
    }
  }
  return false;
}

}  // namespace

const char* failureClassName(FailureClass c) noexcept {
  switch (c) {
    case FailureClass::kNone: return "none";
    case FailureClass::kEstimatorDivergence: return "estimator_divergence";
    case FailureClass::kNoFeasiblePlan: return "no_feasible_plan";
    case FailureClass::kCollisionFloorCeiling: return "collision_floor_ceiling";
    case FailureClass::kCollisionPastGoal: return "collision_past_goal";
    case FailureClass::kCollisionRoom: return "collision_room";
    case FailureClass::kCollisionCorner: return "collision_corner";
    case FailureClass::kCollisionElsewhere: return "collision_elsewhere";
    case FailureClass::kTimeout: return "timeout";
    case FailureClass::kAborted: return "aborted";
    case FailureClass::kIncomplete: return "incomplete";
  }
  return "?";
}

Triage triageRun(const fs::path& run_dir, const sim::World* world, const TriageOptions& o) {
  const nlohmann::json summary = readJson(run_dir / "summary.json");
  Triage t;
  t.outcome = summary.value("outcome", "");
  t.t_s = summary.value("flight_time_s", 0.0);
  if (summary.value("success", false)) return t;
  if (t.outcome == "aborted" || t.outcome == "incomplete") {
    t.failure = t.outcome == "aborted" ? FailureClass::kAborted : FailureClass::kIncomplete;
    t.detail = "outcome " + t.outcome;
    return t;
  }
  const Csv traj = readCsv(run_dir / "trajectory.csv", true);
  if (traj.rows.empty()) throw ConfigError("triage: " + (run_dir / "trajectory.csv").string() + " has no rows");
  const std::size_t last = traj.rows.size() - 1;
  t.where_W = Eigen::Vector2d(cell(traj, last, "true_x"), cell(traj, last, "true_y"));
  std::ostringstream why;

  const std::string estimator = summary.contains("estimation") ? summary["estimation"].value("estimator", "") : "";
  if (estimator != "truth") {
    const double err = cell(traj, last, "est_pos_err_m");
    const auto resets = resetTimes(run_dir / "events.jsonl");
    const bool late_reset = std::any_of(resets.begin(), resets.end(), [&](double r) { return r >= t.t_s - o.divergence_window_s; });
    if (err > o.divergence_error_m || late_reset) {
      t.failure = FailureClass::kEstimatorDivergence;
      why << "position error " << err << " m at the end" << (late_reset ? ", estimator reset in the last seconds" : "");
      t.detail = why.str();
      return t;
    }
  }
  const int infeasible = trailingInfeasible(readCsv(run_dir / "plans.csv", false));
  if (t.outcome == "timeout") {
    const bool stuck = infeasible >= o.infeasible_cycles;
    t.failure = stuck ? FailureClass::kNoFeasiblePlan : FailureClass::kTimeout;
    why << "time limit" << (stuck ? ", the last " + std::to_string(infeasible) + " planning cycles without a feasible plan" : "");
    t.detail = why.str();
    return t;
  }
  if (t.outcome != "collided") {
    t.failure = FailureClass::kIncomplete;
    t.detail = "outcome '" + t.outcome + "'";
    return t;
  }
  // Collisions: where, against the goal and the walls around.
  const nlohmann::json run = readJson(run_dir / "run.json");
  Eigen::Vector2d goal = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (run.contains("goal") && run["goal"].size() >= 2) goal = Eigen::Vector2d(run["goal"][0].get<double>(), run["goal"][1].get<double>());
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < traj.rows.size(); ++k) {
    closest = std::min(closest, (Eigen::Vector2d(cell(traj, k, "true_x"), cell(traj, k, "true_y")) - goal).norm());
  }
  std::optional<sim::World> loaded;
  if (!world) {
    loaded.emplace(sim::World::loadFile(run.value("world", "")));
    world = &*loaded;
  }
  // The floor or the ceiling, when the vehicle ended nearer to one of them than to any wall.
  const double z = cell(traj, last, "true_z");
  const double to_wall = world->signedDistance(t.where_W.x(), t.where_W.y());
  const bool floor_or_ceiling = std::isfinite(z) && std::min(z, world->wallHeight() - z) < to_wall;
  if (!floor_or_ceiling && closest <= o.past_goal_m) {
    t.failure = FailureClass::kCollisionPastGoal;
    why << "collided after passing " << closest << " m from the goal";
    t.detail = why.str();
    return t;
  }
  if (floor_or_ceiling) {
    t.failure = FailureClass::kCollisionFloorCeiling;
    const bool floor = z < 0.5 * world->wallHeight();
    why << "collided with the " << (floor ? "floor" : "ceiling") << " at z = " << z << " m, "
        << (floor ? z : world->wallHeight() - z) << " m from it and " << to_wall << " m from the nearest wall";
    if (closest <= o.past_goal_m) why << ", after passing " << closest << " m from the goal";
  } else {
    why << "collided at (" << t.where_W.x() << ", " << t.where_W.y() << ")";
    if (widerThanCorridor(*world, t.where_W, o)) {
      t.failure = FailureClass::kCollisionRoom;
      why << " in open space wider than a corridor";
    } else if (nearCorner(*world, t.where_W, o)) {
      t.failure = FailureClass::kCollisionCorner;
      why << " near a corner or junction";
    } else {
      t.failure = FailureClass::kCollisionElsewhere;
      why << " between parallel walls";
    }
  }
  if (infeasible > 0) why << ", after " << infeasible << " planning cycles without a feasible plan";
  t.detail = why.str();
  return t;
}

}  // namespace aerobat::apps
