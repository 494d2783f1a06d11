#pragma once
/// \file world_generator.hpp
/// Procedural 2.5D worlds for the navigation benchmark (issue #19): a route of corridors
/// (2.6–5 m wide) from a start to a goal with turns of 30–135°, 45° doglegs, wide S bends,
/// open rooms with pillars (one in the line of flight, the exit on a side), dead-end branches,
/// T-junctions and loops, plus the route's centre line: every turn an arc of radius ≥ the
/// airframe's minimum turn radius at the start speed (turn_radius.hpp), with a clearance of at
/// least the collision radius + a margin along it, measured on the rasterised grid with a
/// distance transform. A layout that overlaps itself or misses the clearance is redrawn.
///
/// Deterministic: world `seed` draws only from core::Rng::stream(seed, "worlds"), with the
/// project's own distributions, so one seed gives the same world on every machine and library.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/worlds/layout_geometry.hpp"

namespace aerobat::worlds {

/// The classes a world is built from; each world has one primary class (seed modulo the count)
/// and up to two more drawn at random.
enum class WorldClass : std::uint8_t { kTurn, kDogleg45, kWideS, kRoom, kDeadEnd, kTJunction, kLoop };
inline constexpr int kWorldClassCount = 7;
/// The tag of a class (`turn`, `dogleg_45`, `wide_s`, `room`, `dead_end`, `t_junction`, `loop`).
[[nodiscard]] const char* worldClassTag(WorldClass c) noexcept;

struct GeneratorOptions {
  double resolution_m = 0.1;
  double wall_height_m = 3.0;
  double flight_height_m = 1.5;    ///< z of start, goal and path
  double corridor_min_m = 2.6;     ///< corridor widths are drawn in [min, max]
  double corridor_max_m = 5.0;
  double turn_min_rad = 30.0 * M_PI / 180.0;   ///< single turns: |angle| in [min, max]
  double turn_max_rad = 135.0 * M_PI / 180.0;
  double min_turn_radius_m = 1.1;  ///< the airframe's (turn_radius.hpp) at the start speed
  double turn_radius_factor = 1.5; ///< arcs of the path have radius factor · min_turn_radius_m
  double required_clearance_m = 0.61;  ///< collision radius + 0.3 m
  double wall_min_m = 1.0;         ///< thinnest wall between parts of the layout that do not join
  int max_attempts = 400;          ///< layouts drawn before giving up on a seed
};

/// A carved (free) or filled (pillar) rectangle.
struct LayoutShape {
  OrientedRect rect;
  bool fill = false;
  std::vector<int> joins;  ///< indices of the shapes it may touch (all others keep wall_min_m away)
};

/// One generated world: its layout, grid, route and what it contains.
struct GeneratedWorld {
  std::string name;
  std::uint64_t seed = 0;
  std::vector<std::string> tags;  ///< classes it contains (sorted, unique)
  std::string description;        ///< one line: what the route does
  std::vector<LayoutShape> shapes;
  std::vector<PathPiece> path;    ///< the route's centre line from start to goal
  double path_length_m = 0.0;
  double min_path_radius_m = 0.0;  ///< smallest arc radius of the path (inf without arcs)
  double min_clearance_m = 0.0;    ///< along the path, from the distance transform of the grid
  double min_width_m = 0.0;        ///< narrowest corridor of the route
  double max_width_m = 0.0;
  std::vector<double> turn_angles_rad;  ///< signed, in route order
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();
  double start_yaw_rad = 0.0;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  int attempts = 0;                ///< layouts drawn until this one passed
  // The grid (origin (0, 0)): row-major, row 0 at y = 0, 1 = occupied.
  int width_cells = 0;
  int height_cells = 0;
  double resolution_m = 0.1;
  double wall_height_m = 3.0;
  std::vector<std::uint8_t> occupied;
};

/// Generate world `seed` (named `name`). Throws core::ConfigError when no layout of the seed
/// passes within options.max_attempts.
[[nodiscard]] GeneratedWorld generateWorld(std::uint64_t seed, const std::string& name, const GeneratorOptions& options);

}  // namespace aerobat::worlds
