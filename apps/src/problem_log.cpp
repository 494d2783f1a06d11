#include "aerobat/apps/problem_log.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "aerobat/core/config.hpp"
#include "aerobat/planning/known_space.hpp"

namespace aerobat::apps {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "aerobat-problems";
constexpr int kVersion = 1;

template <typename V>
json vec(const V& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json points(const std::vector<Eigen::Vector3d>& ps) {
  json a = json::array();
  for (const auto& p : ps) a.push_back(vec(p));
  return a;
}

std::string runLength(const mapping::OccupancyGrid2D& g) {
  std::ostringstream os;
  const auto cells = g.cells();
  const auto letter = [](mapping::CellState c) {
    return c == mapping::CellState::kFree ? 'f' : c == mapping::CellState::kOccupied ? 'o' : 'u';
  };
  for (std::size_t i = 0; i < cells.size();) {
    std::size_t j = i;
    while (j < cells.size() && cells[j] == cells[i]) ++j;
    os << (j - i) << letter(cells[i]);
    i = j;
  }
  return os.str();
}

json gridLine(int id, const mapping::OccupancyGrid2D& g) {
  return {{"grid", id},
          {"width", g.width()},
          {"height", g.height()},
          {"resolution", g.resolution()},
          {"origin", vec(g.origin())},
          {"cells", runLength(g)}};
}

json problemLine(const RecordedProblem& r, int grid_id) {
  const planning::TranscriptionProblem& p = r.problem;
  json field = {{"grid", grid_id}, {"unknown", r.unknown == mapping::UnknownPolicy::kFree ? "free" : "occupied"}};
  if (r.known_space) field["footprint"] = {{"p", vec(r.footprint_p_W)}, {"m", r.footprint_m}};
  if (r.known_space && r.dilation_m > 0.0) field["dilation_m"] = r.dilation_m;
  json line = {{"problem", r.seq},
               {"t_plan_ns", r.t_plan_ns},
               {"t_start_ns", p.t_start_ns},
               {"x_initial", vec(p.x_initial)},
               {"x_final", vec(p.x_final)},
               {"u_guess", vec(p.u_guess)},
               {"guide_duration_s", p.guide_duration_s},
               {"guide_p_W", points(p.guide_p_W)},
               {"at_goal", p.at_goal},
               {"features_W", points(p.features_W)},
               {"field", field},
               {"result", {{"feasible", r.feasible}, {"iterations", r.iterations}, {"visibility", r.visibility}}}};
  if (p.final_box) line["final_box"] = vec(*p.final_box);  // a recovery cycle's box
  if (!r.warm_start.empty()) {
    json xs = json::array(), us = json::array(), xds = json::array();
    for (const auto& x : r.warm_start.x) xs.push_back(vec(x));
    for (const auto& u : r.warm_start.u) us.push_back(vec(u));
    for (const auto& xd : r.warm_start.xdot) xds.push_back(vec(xd));
    line["warm_start"] = {
        {"t_start_ns", r.warm_start.t_start_ns}, {"h_s", r.warm_start.h_s}, {"x", xs}, {"u", us}, {"xdot", xds}};
  }
  return line;
}

/// Reading: every error names the file and line.
struct Reader {
  std::string where;

  [[noreturn]] void fail(const std::string& what) const { throw core::ConfigError(where + ": " + what); }

  const json& at(const json& j, const char* key) const {
    if (!j.is_object() || !j.contains(key)) fail(std::string("missing '") + key + "'");
    return j.at(key);
  }
  double number(const json& j, const char* key) const {
    const json& v = at(j, key);
    if (!v.is_number()) fail(std::string("'") + key + "' is not a number");
    return v.get<double>();
  }
  template <typename V>
  V vector(const json& v, const char* key) const {
    V out;
    if (!v.is_array() || static_cast<Eigen::Index>(v.size()) != out.size()) {
      fail(std::string("'") + key + "' must hold " + std::to_string(out.size()) + " numbers");
    }
    for (Eigen::Index i = 0; i < out.size(); ++i) {
      if (!v[static_cast<std::size_t>(i)].is_number()) fail(std::string("'") + key + "' holds a non-number");
      out[i] = v[static_cast<std::size_t>(i)].get<double>();
    }
    return out;
  }
  template <typename V>
  V vector(const json& j, const char* key, int /*tag*/) const {
    return vector<V>(at(j, key), key);
  }
  std::vector<Eigen::Vector3d> points(const json& j, const char* key) const {
    const json& a = at(j, key);
    if (!a.is_array()) fail(std::string("'") + key + "' is not a list");
    std::vector<Eigen::Vector3d> out;
    for (const auto& p : a) out.push_back(vector<Eigen::Vector3d>(p, key));
    return out;
  }
  mapping::OccupancyGrid2D grid(const json& j) const {
    const auto w = static_cast<long>(number(j, "width"));
    const auto h = static_cast<long>(number(j, "height"));
    if (w <= 0 || h <= 0 || w > 100000 || h > 100000 || w * h > 100'000'000L) fail("grid size out of range");
    const std::string rle = at(j, "cells").get<std::string>();
    std::vector<mapping::CellState> cells;
    cells.reserve(static_cast<std::size_t>(w * h));
    std::size_t i = 0;
    while (i < rle.size()) {
      std::size_t n = 0, used = 0;
      try {
        n = std::stoul(rle.substr(i, 12), &used);
      } catch (const std::exception&) {
        fail("grid cells: bad run length");
      }
      i += used;
      if (i >= rle.size() || n == 0 || cells.size() + n > static_cast<std::size_t>(w * h)) fail("grid cells: bad run");
      const char c = rle[i++];
      const auto state = c == 'f' ? mapping::CellState::kFree
                         : c == 'o' ? mapping::CellState::kOccupied
                         : c == 'u' ? mapping::CellState::kUnknown
                                    : (fail("grid cells: bad state letter"), mapping::CellState::kUnknown);
      cells.insert(cells.end(), n, state);
    }
    if (cells.size() != static_cast<std::size_t>(w * h)) fail("grid cells: wrong cell count");
    return mapping::OccupancyGrid2D::fromCells(static_cast<int>(w), static_cast<int>(h), number(j, "resolution"),
                                               vector<Eigen::Vector2d>(j, "origin", 0), cells);
  }
};

}  // namespace

mapping::DistanceField2D RecordedProblem::field() const {
  if (!grid) throw std::logic_error("RecordedProblem::field: no grid");
  if (known_space) return planning::knownSpaceField(*grid, footprint_p_W, footprint_m, dilation_m);
  return mapping::DistanceField2D(*grid, unknown);
}

ProblemLogSink::ProblemLogSink(const std::filesystem::path& path, const std::string& mission,
                               const std::vector<std::string>& sets, unsigned long seed)
    : file_(path) {
  const json header = {{"format", kFormat}, {"version", kVersion}, {"mission", mission}, {"set", sets}, {"seed", seed}};
  file_.append(header.dump() + "\n");
}

void ProblemLogSink::write(const RecordBatch& batch) noexcept {
  try {
    std::string text;
    for (const PlanPtr& plan : batch.plans) {
      if (!plan || !plan->problem || !plan->problem->grid) continue;
      const RecordedProblem& r = *plan->problem;
      auto [it, inserted] = grid_ids_.try_emplace(r.grid.get(), static_cast<int>(grid_ids_.size()));
      if (inserted) {
        grids_.push_back(r.grid);
        text += gridLine(it->second, *r.grid).dump() + "\n";
      }
      text += problemLine(r, it->second).dump() + "\n";
    }
    if (!text.empty()) file_.append(text);
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): formatting cannot fail but for memory
  }
}

void ProblemLogSink::finish() { file_.close(); }

ProblemLog readProblemLog(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw core::ConfigError(path.string() + ": cannot open");
  ProblemLog log;
  std::unordered_map<int, std::shared_ptr<const mapping::OccupancyGrid2D>> grids;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    Reader rd{path.string() + ":" + std::to_string(line_no)};
    if (text.empty()) continue;
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {
      rd.fail(std::string("not JSON (") + e.what() + ")");
    }
    try {
      if (line_no == 1) {
        if (!j.is_object() || j.value("format", std::string()) != kFormat) rd.fail("not an aerobat problem log");
        if (j.value("version", 0) != kVersion) rd.fail("unsupported version");
        log.mission = rd.at(j, "mission").get<std::string>();
        log.sets = rd.at(j, "set").get<std::vector<std::string>>();
        log.seed = rd.at(j, "seed").get<unsigned long>();
        continue;
      }
      if (j.contains("grid") && !j.contains("problem")) {
        const int id = rd.at(j, "grid").get<int>();
        grids[id] = std::make_shared<const mapping::OccupancyGrid2D>(rd.grid(j));
        continue;
      }
      RecordedProblem r;
      r.seq = rd.at(j, "problem").get<std::uint64_t>();
      r.t_plan_ns = rd.at(j, "t_plan_ns").get<core::TimeNs>();
      planning::TranscriptionProblem& p = r.problem;
      p.t_start_ns = rd.at(j, "t_start_ns").get<core::TimeNs>();
      p.x_initial = rd.vector<core::StateVector>(j, "x_initial", 0);
      p.x_final = rd.vector<core::StateVector>(j, "x_final", 0);
      p.u_guess = rd.vector<core::InputVector>(j, "u_guess", 0);
      p.guide_duration_s = rd.number(j, "guide_duration_s");
      p.guide_p_W = rd.points(j, "guide_p_W");
      p.at_goal = rd.at(j, "at_goal").get<bool>();
      p.features_W = rd.points(j, "features_W");
      if (j.contains("final_box")) p.final_box = rd.vector<planning::StateBox>(j, "final_box", 0);
      const json& f = rd.at(j, "field");
      const auto g = grids.find(rd.at(f, "grid").get<int>());
      if (g == grids.end()) rd.fail("field names a grid not defined before it");
      r.grid = g->second;
      const std::string unknown = rd.at(f, "unknown").get<std::string>();
      if (unknown != "free" && unknown != "occupied") rd.fail("field.unknown must be free or occupied");
      r.unknown = unknown == "free" ? mapping::UnknownPolicy::kFree : mapping::UnknownPolicy::kOccupied;
      if (f.contains("footprint")) {
        r.known_space = true;
        r.footprint_p_W = rd.vector<Eigen::Vector2d>(rd.at(f, "footprint"), "p", 0);
        r.footprint_m = rd.number(rd.at(f, "footprint"), "m");
        if (f.contains("dilation_m")) r.dilation_m = rd.number(f, "dilation_m");
      }
      if (j.contains("warm_start")) {
        const json& w = j.at("warm_start");
        r.warm_start.t_start_ns = rd.at(w, "t_start_ns").get<core::TimeNs>();
        r.warm_start.h_s = rd.number(w, "h_s");
        for (const auto& x : rd.at(w, "x")) r.warm_start.x.push_back(rd.vector<core::StateVector>(x, "x"));
        for (const auto& u : rd.at(w, "u")) r.warm_start.u.push_back(rd.vector<core::InputVector>(u, "u"));
        for (const auto& xd : rd.at(w, "xdot")) r.warm_start.xdot.push_back(rd.vector<core::StateVector>(xd, "xdot"));
        if (r.warm_start.x.size() != r.warm_start.u.size() || r.warm_start.x.size() != r.warm_start.xdot.size()) {
          rd.fail("warm_start: x, u and xdot differ in length");
        }
        r.warm_start.feasible = true;
      }
      const json& res = rd.at(j, "result");
      r.feasible = rd.at(res, "feasible").get<bool>();
      r.iterations = rd.at(res, "iterations").get<int>();
      r.visibility = rd.number(res, "visibility");
      log.problems.push_back(std::move(r));
    } catch (const json::exception& e) {
      rd.fail(std::string("bad value (") + e.what() + ")");
    }
  }
  if (line_no == 0) throw core::ConfigError(path.string() + ": empty file");
  return log;
}

}  // namespace aerobat::apps
