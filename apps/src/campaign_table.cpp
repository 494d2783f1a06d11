// The tables of `aerobat campaign` (DESIGN.md §5): table.md in the thesis layout and table.json.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "aerobat/apps/campaign_command.hpp"
#include "aerobat/apps/json_text.hpp"
#include "aerobat/core/stats.hpp"

namespace aerobat::apps {
namespace {

/// Aggregates of one cell, shared by the markdown and JSON tables.
struct CellFigures {
  std::map<std::string, long> outcomes;
  long crashed = 0;                          ///< ended without a summary, not aborted
  std::vector<unsigned long> failed_seeds;   ///< completed without success, or crashed
  std::vector<unsigned long> aborted_seeds;  ///< stopped by a signal: neither success nor failure
  double mean_flight_time_s = 0.0;          ///< successful runs
  double median_goal_distance_m = 0.0;
  double mean_rmse_m = 0.0;
  double mean_final_error_m = 0.0;
  double mean_visibility = 0.0;        ///< per camera frame, completed runs
  double mean_features_tracked = 0.0;
  double feasible_ratio = 0.0;
  long long planning_misses = 0, control_misses = 0;
  double mean_wall_s = 0.0;
  double speedup = 0.0;  ///< simulated flight time / wall time, summed over completed runs
};

CellFigures figuresOf(const CampaignCellResult& c) {
  CellFigures f;
  std::vector<double> flight, goal, rmse, final_err, wall, visibility, tracked;
  long long solves = 0, feasible = 0;
  double sim_s = 0.0, wall_s = 0.0;
  for (const auto& r : c.runs) {
    if (r.aborted) {
      f.aborted_seeds.push_back(r.seed);
      if (r.completed) ++f.outcomes[r.outcome];  // outcome "aborted"
      continue;
    }
    if (!r.completed) {
      ++f.crashed;
      f.failed_seeds.push_back(r.seed);
      continue;
    }
    ++f.outcomes[r.outcome];
    if (r.success) {
      flight.push_back(r.flight_time_s);
    } else {
      f.failed_seeds.push_back(r.seed);
    }
    goal.push_back(r.goal_distance_m);
    rmse.push_back(r.position_rmse_m);
    final_err.push_back(r.final_position_error_m);
    visibility.push_back(r.visibility_mean);
    tracked.push_back(r.features_tracked_mean);
    wall.push_back(r.wall_s);
    solves += r.solves;
    feasible += r.feasible;
    f.planning_misses += r.planning_misses;
    f.control_misses += r.control_misses;
    sim_s += r.flight_time_s;
    wall_s += r.wall_s;
  }
  f.mean_flight_time_s = core::mean(flight);
  f.median_goal_distance_m = core::median(goal);
  f.mean_rmse_m = core::mean(rmse);
  f.mean_final_error_m = core::mean(final_err);
  f.mean_visibility = core::mean(visibility);
  f.mean_features_tracked = core::mean(tracked);
  f.feasible_ratio = solves ? static_cast<double>(feasible) / static_cast<double>(solves) : 0.0;
  f.mean_wall_s = core::mean(wall);
  f.speedup = wall_s > 0.0 ? sim_s / wall_s : 0.0;
  return f;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

/// Successes / runs that ended on their own (aborted runs are neither).
std::string ratio(const CampaignCellResult& c) {
  return std::to_string(c.successes()) + "/" + std::to_string(static_cast<long>(c.runs.size()) - c.aborted());
}

std::string seedList(const std::vector<unsigned long>& seeds) {
  std::string out;
  for (const auto s : seeds) out += (out.empty() ? "" : " ") + std::to_string(s);
  return out.empty() ? "–" : out;
}

/// Index of the cell whose settings are `want` (all keys), or npos.
std::size_t findCell(const std::vector<CampaignCellResult>& cells, const CampaignCell& want) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i].cell == want) return i;
  }
  return std::string::npos;
}

}  // namespace

std::string campaignCellLabel(const CampaignCell& cell) {
  if (cell.empty()) return "all";
  std::string s;
  for (const auto& [k, v] : cell) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s;
}

long CampaignCellResult::successes() const {
  return static_cast<long>(std::count_if(runs.begin(), runs.end(), [](const auto& r) { return r.completed && r.success && !r.aborted; }));
}

long CampaignCellResult::completed() const {
  return static_cast<long>(std::count_if(runs.begin(), runs.end(), [](const auto& r) { return r.completed; }));
}

long CampaignCellResult::aborted() const {
  return static_cast<long>(std::count_if(runs.begin(), runs.end(), [](const auto& r) { return r.aborted; }));
}

std::string campaignTableMarkdown(const CampaignArgs& args, const std::vector<CampaignCellResult>& cells) {
  std::string md = "# Campaign: " + args.mission + "\n\n";
  md += std::to_string(args.runs) + " lockstep runs per setting, seeds " + std::to_string(args.seed) + "–" +
        std::to_string(args.seed + static_cast<unsigned long>(args.runs) - 1) + ".";
  for (const auto& s : args.sets) md += " `--set " + s + "`";
  md += "\n\nSuccesses / runs (success: within the goal tolerance, no collision).\n\n";

  const auto& vary = args.varies;
  if (vary.empty()) {
    md += "| mission | successes / runs |\n|---|---|\n| " + args.mission + " | " + ratio(cells.at(0)) + " |\n";
  } else if (vary.size() == 1) {
    md += "| " + vary[0].first + " | successes / runs |\n|---|---|\n";
    for (const auto& c : cells) md += "| " + c.cell[0].second + " | " + ratio(c) + " |\n";
  } else {
    // Rows: combinations of every key but the last; columns: the last key's values.
    const auto& [col_key, col_values] = vary.back();
    std::string row_keys;
    for (std::size_t i = 0; i + 1 < vary.size(); ++i) row_keys += (i ? ", " : "") + vary[i].first;
    md += "| " + row_keys + " \\ " + col_key + " |";
    for (const auto& v : col_values) md += " " + v + " |";
    md += "\n|---|";
    for (std::size_t i = 0; i < col_values.size(); ++i) md += "---|";
    md += "\n";
    for (std::size_t start = 0; start < cells.size(); start += col_values.size()) {
      const CampaignCell& first = cells[start].cell;
      std::string row_label;
      for (std::size_t i = 0; i + 1 < first.size(); ++i) row_label += (i ? ", " : "") + first[i].second;
      md += "| " + row_label + " |";
      for (const auto& v : col_values) {
        CampaignCell want(first.begin(), first.end() - 1);
        want.emplace_back(col_key, v);
        const std::size_t idx = findCell(cells, want);
        md += " " + (idx == std::string::npos ? std::string("–") : ratio(cells[idx])) + " |";
      }
      md += "\n";
    }
  }

  long aborted = 0;
  for (const auto& c : cells) aborted += c.aborted();
  if (aborted > 0) {
    md += "\n" + std::to_string(aborted) +
          " run(s) aborted (stopped by a signal), left out of the successes / runs above; their seeds are in the "
          "last column below.\n";
  }

  md += "\n## Per setting\n\n";
  md += "| setting | successes | reached | collided | timeout | aborted | crashed | flight time (s, successes) "
        "| goal distance p50 (m) | position RMSE (m) | final error (m) | feasible solves | planning misses "
        "| control misses | wall per run (s) | × real time | failed seeds | aborted seeds | visibility | features tracked |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : cells) {
    const CellFigures f = figuresOf(c);
    auto count = [&f](const char* o) {
      const auto it = f.outcomes.find(o);
      return std::to_string(it == f.outcomes.end() ? 0 : it->second);
    };
    md += "| " + campaignCellLabel(c.cell) + " | " + ratio(c) + " | " + count("reached") + " | " + count("collided") + " | " +
          count("timeout") + " | " + std::to_string(f.aborted_seeds.size()) + " | " + std::to_string(f.crashed) + " | " +
          fmt("%.2f", f.mean_flight_time_s) + " | " + fmt("%.2f", f.median_goal_distance_m) + " | " +
          fmt("%.3f", f.mean_rmse_m) + " | " + fmt("%.3f", f.mean_final_error_m) + " | " +
          fmt("%.0f%%", 100.0 * f.feasible_ratio) + " | " + std::to_string(f.planning_misses) + " | " +
          std::to_string(f.control_misses) + " | " + fmt("%.1f", f.mean_wall_s) + " | " + fmt("%.1f", f.speedup) +
          " | " + seedList(f.failed_seeds) + " | " + seedList(f.aborted_seeds) + " | " + fmt("%.1f", f.mean_visibility) +
          " | " + fmt("%.1f", f.mean_features_tracked) + " |\n";
  }
  // Why each failed run failed (failure_triage.hpp), per setting.
  std::string failures;
  for (const auto& c : cells) {
    for (const auto& r : c.runs) {
      if (r.failure_class.empty()) continue;
      failures += "| " + campaignCellLabel(c.cell) + " | " + std::to_string(r.seed) + " | " + r.failure_class + " | " +
                  r.failure_detail + " |\n";
    }
  }
  if (!failures.empty()) md += "\n## Failed runs\n\n| setting | seed | class | evidence |\n|---|---|---|---|\n" + failures;
  md += "\nFlown paths, one picture per setting (reached blue, collided red with × where, other outcomes grey):";
  for (const auto& c : cells) md += " [" + campaignCellLabel(c.cell) + "](" + cellFolderName(c.cell) + ".paths.svg)";
  md += "\n";
  return md;
}

std::string campaignTableJson(const CampaignArgs& args, const std::vector<CampaignCellResult>& cells) {
  Json j;
  j["mission"] = args.mission;
  j["runs_per_setting"] = args.runs;
  j["base_seed"] = args.seed;
  j["sets"] = args.sets;
  j["vary"] = Json::array();
  for (const auto& [k, values] : args.varies) j["vary"].push_back(Json{{"key", k}, {"values", values}});
  j["cells"] = Json::array();
  for (const auto& c : cells) {
    const CellFigures f = figuresOf(c);
    const long ended = static_cast<long>(c.runs.size()) - c.aborted();  // the success rate's runs
    Json cell;
    cell["settings"] = Json::object();
    for (const auto& [k, v] : c.cell) cell["settings"][k] = v;
    cell["folder"] = cellFolderName(c.cell);
    cell["paths_svg"] = cellFolderName(c.cell) + ".paths.svg";
    cell["runs"] = static_cast<long>(c.runs.size());
    cell["completed"] = c.completed();
    cell["successes"] = c.successes();
    cell["aborted"] = c.aborted();
    cell["success_rate"] = ended == 0 ? 0.0 : static_cast<double>(c.successes()) / static_cast<double>(ended);
    cell["outcomes"] = Json::object();
    for (const auto& [o, n] : f.outcomes) cell["outcomes"][o] = n;
    cell["crashed"] = f.crashed;
    cell["failed_seeds"] = f.failed_seeds;
    cell["aborted_seeds"] = f.aborted_seeds;
    cell["mean_flight_time_s"] = f.mean_flight_time_s;
    cell["median_goal_distance_m"] = f.median_goal_distance_m;
    cell["mean_position_rmse_m"] = f.mean_rmse_m;
    cell["mean_final_position_error_m"] = f.mean_final_error_m;
    cell["mean_visibility"] = f.mean_visibility;
    cell["mean_features_tracked"] = f.mean_features_tracked;
    cell["planner_feasible_ratio"] = f.feasible_ratio;
    cell["planning_deadline_misses"] = f.planning_misses;
    cell["control_deadline_misses"] = f.control_misses;
    cell["mean_wall_s"] = f.mean_wall_s;
    cell["speedup_vs_realtime"] = f.speedup;
    cell["run_results"] = Json::array();
    for (const auto& r : c.runs) {
      Json run{{"seed", r.seed}, {"completed", r.completed}, {"aborted", r.aborted}};
      if (!r.failure_class.empty()) {
        run["failure_class"] = r.failure_class;
        run["failure_detail"] = r.failure_detail;
      }
      if (!r.completed) {
        run["failure"] = r.failure;
      } else {
        run["outcome"] = r.outcome;
        run["success"] = r.success;
        run["goal_distance_m"] = r.goal_distance_m;
        run["flight_time_s"] = r.flight_time_s;
        run["min_clearance_m"] = r.min_clearance_m;
        run["position_rmse_m"] = r.position_rmse_m;
        run["final_position_error_m"] = r.final_position_error_m;
        run["visibility_mean"] = r.visibility_mean;
        run["features_tracked_mean"] = r.features_tracked_mean;
        run["solves"] = r.solves;
        run["feasible"] = r.feasible;
        run["solve_p50_ms"] = r.solve_p50_ms;
        run["planning_deadline_misses"] = r.planning_misses;
        run["control_deadline_misses"] = r.control_misses;
        run["wall_s"] = r.wall_s;
      }
      cell["run_results"].push_back(std::move(run));
    }
    j["cells"].push_back(std::move(cell));
  }
  return jsonText(j) + "\n";
}

}  // namespace aerobat::apps
