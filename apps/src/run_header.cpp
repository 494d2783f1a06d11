#include "aerobat/apps/run_header.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include "aerobat/apps/atomic_file.hpp"
#include "aerobat/apps/json_text.hpp"
#include "aerobat/core/config.hpp"

namespace aerobat::apps {

RunHeader runHeaderOf(const Mission& mission, const RunArgs& args) {
  RunHeader h;
  h.mission = mission.name;
  h.seed = mission.seed;
  h.clock = args.clock;
  h.estimator = mission.estimator;
  h.map = mission.map;
  h.goal_W = mission.goal.position_W;
  h.goal_tolerance_m = mission.goal.tolerance_m;
  h.time_limit_s = mission.time_limit_s;
  std::error_code ec;
  h.world_path = std::filesystem::absolute(mission.world_path, ec);
  if (ec) h.world_path = mission.world_path;
  for (const auto& f : mission.faults) h.faults.push_back(f.text());
  for (const auto& f : args.faults) h.faults.push_back(f.text());
  return h;
}

void writeRunHeader(const std::filesystem::path& dir, const RunHeader& h) {
  Json j{{"mission", h.mission},
         {"seed", static_cast<unsigned long long>(h.seed)},
         {"clock", std::string(core::name(h.clock))},
         {"estimator", std::string(core::name(h.estimator))},
         {"map", std::string(core::name(h.map))},
         {"goal", Json::array({h.goal_W.x(), h.goal_W.y(), h.goal_W.z()})},
         {"goal_tolerance_m", h.goal_tolerance_m},
         {"time_limit_s", h.time_limit_s},
         {"world", h.world_path.string()}};
  if (!h.faults.empty()) j["faults"] = h.faults;
  writeFileAtomically(dir / "run.json", jsonText(j) + "\n");
}

namespace {
template <typename E, std::size_t N>
E enumFrom(const std::array<core::EnumName<E>, N>& names, const std::string& text, const std::string& what) {
  for (const auto& n : names) {
    if (n.name == text) return n.value;
  }
  throw core::ConfigError(what + ": unknown value '" + text + "'");
}
}  // namespace

RunHeader readRunHeader(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw core::ConfigError(path.string() + ": cannot read it (not a run's --out folder?)");
  RunHeader h;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    h.mission = j.at("mission").get<std::string>();
    h.seed = j.at("seed").get<unsigned long>();
    const std::string file = path.string();
    h.clock = enumFrom(core::kClockKindNames, j.at("clock").get<std::string>(), file + ": clock");
    h.estimator = enumFrom(core::kEstimatorKindNames, j.at("estimator").get<std::string>(), file + ": estimator");
    h.map = enumFrom(core::kMapModeNames, j.at("map").get<std::string>(), file + ": map");
    const auto& g = j.at("goal");
    h.goal_W = Eigen::Vector3d(g.at(0).get<double>(), g.at(1).get<double>(), g.at(2).get<double>());
    h.goal_tolerance_m = j.at("goal_tolerance_m").get<double>();
    h.time_limit_s = j.at("time_limit_s").get<double>();
    h.world_path = j.at("world").get<std::string>();
    if (j.contains("faults")) h.faults = j.at("faults").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw core::ConfigError(path.string() + ": not a run header (" + e.what() + ")");
  }
  return h;
}

}  // namespace aerobat::apps
