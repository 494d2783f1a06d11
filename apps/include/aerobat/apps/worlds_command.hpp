#pragma once
/// \file worlds_command.hpp
/// `aerobat worlds generate --seed S --count N --out DIR [--airframe FILE] [--speed V]`:
/// N procedural worlds (worlds/world_generator.hpp), world i from seed S + i, each written as
/// DIR/world_SSSS.{pgm,yaml,mission.yaml,path.csv}, with DIR/index.yaml, DIR/index.md and a
/// copy of the airframe in DIR/airframes/ (so the folder flies from anywhere).

#include "aerobat/apps/cli.hpp"

namespace aerobat::apps {

/// Generate the worlds; one progress line per world. Returns the exit code (0; 1 when a seed
/// yields no world that passes its checks).
int worldsCommand(const WorldsArgs& args);

}  // namespace aerobat::apps
