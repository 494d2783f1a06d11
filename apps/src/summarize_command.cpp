#include "aerobat/apps/summarize_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aerobat/apps/atomic_file.hpp"
#include "aerobat/apps/run_header.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/core/stats.hpp"
#include "aerobat/sim/world.hpp"

namespace aerobat::apps {
namespace {

/// The fields of one CSV line (RFC 4180 quoting, as csvField writes it).
std::vector<std::string> csvSplit(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

/// A CSV file read whole: its columns by name and its complete rows (a last line without
/// its '\n' — a write the run did not finish — is left out).
struct Table {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<std::string>> rows;

  [[nodiscard]] std::size_t at(const std::string& name, const std::filesystem::path& file) const {
    const auto it = column.find(name);
    if (it == column.end()) throw core::ConfigError(file.string() + ": no column '" + name + "'");
    return it->second;
  }
};

Table readTable(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw core::ConfigError(file.string() + ": cannot read it (not a run's --out folder?)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Table t;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a partial last row
    const std::vector<std::string> fields = csvSplit(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line_no == 1) {
      for (std::size_t i = 0; i < fields.size(); ++i) t.column[fields[i]] = i;
      continue;
    }
    if (fields.size() != t.column.size()) {
      throw core::ConfigError(file.string() + ":" + std::to_string(line_no) + ": " + std::to_string(fields.size()) +
                              " fields, the header has " + std::to_string(t.column.size()));
    }
    t.rows.push_back(fields);
  }
  if (line_no == 0) throw core::ConfigError(file.string() + ": empty (no header)");
  return t;
}

double number(const std::string& text, const std::filesystem::path& file) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): reported below
  }
  throw core::ConfigError(file.string() + ": '" + text + "' is not a number");
}

/// Flight figures from trajectory.csv: time, goal distance, clearance, estimation error.
void summariseTrajectory(const std::filesystem::path& dir, const RunHeader& h, RunSummary& s) {
  const std::filesystem::path file = dir / "trajectory.csv";
  const Table t = readTable(file);
  const std::size_t ct = t.at("t", file), cx = t.at("true_x", file), cy = t.at("true_y", file),
                    cz = t.at("true_z", file), ce = t.at("est_pos_err_m", file);
  std::unique_ptr<sim::World> world;
  try {
    world = std::make_unique<sim::World>(sim::World::loadFile(h.world_path));
  } catch (const std::exception& e) {
    throw core::ConfigError((dir / "run.json").string() + ": world " + h.world_path.string() +
                            " cannot be loaded (" + e.what() + ")");
  }
  double sq = 0.0;
  std::size_t n = 0;
  s.min_clearance_m = t.rows.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (const auto& row : t.rows) {
    const Eigen::Vector3d p(number(row[cx], file), number(row[cy], file), number(row[cz], file));
    s.min_clearance_m =
        std::min({s.min_clearance_m, world->signedDistance(p.x(), p.y()), p.z(), world->wallHeight() - p.z()});
    s.flight_time_s = number(row[ct], file);
    s.goal_distance_m = (p - h.goal_W).norm();
    if (!row[ce].empty()) {
      const double e = number(row[ce], file);
      sq += e * e;
      ++n;
      s.final_position_error_m = e;
    }
  }
  s.position_rmse_m = n ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
}

void summarisePlans(const std::filesystem::path& dir, RunSummary& s) {
  const std::filesystem::path file = dir / "plans.csv";
  const Table t = readTable(file);
  const std::size_t cf = t.at("feasible", file), cs = t.at("solve_ms", file), cc = t.at("cycle_ms", file);
  std::vector<double> solve, cycle;
  for (const auto& row : t.rows) {
    ++s.solves;
    if (row[cf] == "1") ++s.feasible;
    solve.push_back(number(row[cs], file));
    cycle.push_back(number(row[cc], file));
  }
  s.solve_p50_ms = core::percentile(solve, 0.5);
  s.solve_p99_ms = core::percentile(solve, 0.99);
  s.cycle_p99_ms = core::percentile(cycle, 0.99);
}

/// The outcome the events name (incomplete when none does) and the divergences.
void summariseEvents(const std::filesystem::path& dir, RunSummary& s) {
  const std::filesystem::path file = dir / "events.jsonl";
  std::ifstream in(file);
  if (!in) throw core::ConfigError(file.string() + ": cannot read it (not a run's --out folder?)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  s.outcome = core::Outcome::kIncomplete;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a partial last line
    ++line_no;
    std::string kind;
    try {
      kind = nlohmann::json::parse(text.substr(pos, end - pos)).at("kind").get<std::string>();
    } catch (const nlohmann::json::exception& e) {
      throw core::ConfigError(file.string() + ":" + std::to_string(line_no) + ": not an event (" + e.what() + ")");
    }
    pos = end + 1;
    if (kind == "estimator_reset") ++s.divergences;
    if (s.outcome != core::Outcome::kIncomplete) continue;  // the first end of the flight counts
    if (kind == "goal_reached") s.outcome = core::Outcome::kReached;
    if (kind == "collision") s.outcome = core::Outcome::kCollided;
    if (kind == "timeout") s.outcome = core::Outcome::kTimeout;
    if (kind == "aborted") s.outcome = core::Outcome::kAborted;
  }
}

}  // namespace

RunSummary summarizeRecording(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw core::ConfigError("summarize " + dir.string() + ": not a directory");
  const RunHeader h = readRunHeader(dir / "run.json");
  RunSummary s;
  s.mission = h.mission;
  s.seed = h.seed;
  s.clock = h.clock;
  s.estimator = h.estimator;
  summariseTrajectory(dir, h, s);
  summarisePlans(dir, s);
  summariseEvents(dir, s);
  s.success = s.outcome == core::Outcome::kReached;
  return s;
}

int summarizeCommand(const std::filesystem::path& dir) {
  const RunSummary s = summarizeRecording(dir);
  writeFileAtomically(dir / "summary.json", summaryJson(s));
  std::printf("%s: %s after %.2f s; summary in %s\n", s.mission.c_str(), std::string(core::name(s.outcome)).c_str(),
              s.flight_time_s, (dir / "summary.json").c_str());
  return 0;
}

}  // namespace aerobat::apps
