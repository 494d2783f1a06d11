#include "aerobat/apps/worlds_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "aerobat/core/config.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/worlds/turn_radius.hpp"
#include "aerobat/worlds/world_generator.hpp"
#include "aerobat/worlds/world_writer.hpp"

namespace aerobat::apps {
namespace {

using core::ConfigError;

std::string worldName(unsigned long seed) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "world_%04lu", seed);
  return buf;
}

}  // namespace

int worldsCommand(const WorldsArgs& a) {
  namespace fs = std::filesystem;
  const model::AirframeParams airframe = model::loadAirframe(a.airframe);
  const worlds::TurnRadius turn = worlds::minTurnRadius(airframe, a.speed_mps);
  worlds::GeneratorOptions gen;
  gen.min_turn_radius_m = turn.radius_m;
  gen.required_clearance_m = airframe.collision_radius_m + 0.3;

  const fs::path dir(a.out_dir);
  std::error_code ec;
  fs::create_directories(dir / "airframes", ec);
  if (ec) throw ConfigError("worlds generate: --out '" + a.out_dir + "': cannot create it (" + ec.message() + ")");
  const fs::path airframe_copy = dir / "airframes" / fs::path(a.airframe).filename();
  fs::copy_file(a.airframe, airframe_copy, fs::copy_options::overwrite_existing, ec);
  if (ec) throw ConfigError("worlds generate: cannot copy " + a.airframe + " into " + airframe_copy.string());

  worlds::MissionFileOptions mission;
  mission.airframe = "airframes/" + fs::path(a.airframe).filename().string();
  mission.speed_mps = a.speed_mps;
  mission.min_turn_radius_m = turn.radius_m;
  mission.required_clearance_m = gen.required_clearance_m;
  std::printf("worlds: airframe %s at %.1f m/s: minimum turn radius %.2f m (load factor %.2f, bank %.0f deg); path arcs "
              "%.2f m, clearance >= %.2f m\n",
              airframe.name.c_str(), a.speed_mps, turn.radius_m, turn.load_factor, turn.bank_rad * 180.0 / M_PI,
              turn.radius_m * gen.turn_radius_factor, gen.required_clearance_m);
  std::vector<worlds::GeneratedWorld> made;
  for (long i = 0; i < a.count; ++i) {
    const unsigned long seed = a.seed + static_cast<unsigned long>(i);
    try {
      made.push_back(worlds::generateWorld(seed, worldName(seed), gen));
    } catch (const ConfigError& e) {
      std::fprintf(stderr, "aerobat: %s\n", e.what());
      return 1;
    }
    const auto& w = made.back();
    worlds::writeWorldFiles(w, dir, mission);
    std::string tags;
    for (const auto& t : w.tags) tags += (tags.empty() ? "" : ",") + t;
    std::printf("world %ld/%ld %s: %s; route %.1f m, clearance %.2f m, %d draw%s\n", i + 1, a.count, w.name.c_str(),
                tags.c_str(), w.path_length_m, w.min_clearance_m, w.attempts, w.attempts == 1 ? "" : "s");
    std::fflush(stdout);
  }
  worlds::writeIndex(made, dir, mission);
  std::printf("worlds: %ld written to %s (index.md)\n", a.count, dir.string().c_str());
  return 0;
}

}  // namespace aerobat::apps
