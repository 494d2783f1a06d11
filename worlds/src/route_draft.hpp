#pragma once
// A route being drawn (private to world_generator.cpp): legs, the turns between them and what
// hangs off them (branches, overruns, T arms, rooms, loop chords), in route-local numbers
// before any geometry is fixed.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/random.hpp"
#include "aerobat/worlds/world_generator.hpp"

namespace aerobat::worlds::detail {

struct Leg {
  double straight_m = 0.0;  ///< free straight between the arcs at its ends
  double width_m = 3.0;
};

enum class AttachKind { kBranch, kOverrun, kTArm, kRoom, kChord, kBump };

struct Attachment {
  AttachKind kind = AttachKind::kBranch;
  int index = 0;          ///< branch: leg; overrun, T arm, room: turn; chord: first of its four turns
  double angle_rad = 0;   ///< branch: from the leg's heading, left > 0
  double length_m = 0;    ///< branch, overrun, T arm: beyond the corridor's wall
  double width_m = 0;     ///< branch, bump
  // Bump (a loop whose other way is the route's own straight): arms at along_m and
  // along_m + length_m on the leg (from its first vertex; < 0 behind the start), offset_m out
  // to the side angle_rad's sign names.
  double along_m = 0, offset_m = 0;
  // Room, in the frame of its turn's vertex (x: incoming heading, y: towards the exit side).
  double back_m = 0, ahead_m = 0, exit_side_m = 0, other_side_m = 0;
  std::vector<Eigen::Vector3d> pillars;  ///< room frame [x, y, half size]; the first one in the line of flight
};

class RouteDraft {
 public:
  RouteDraft(core::Rng& rng, const GeneratorOptions& o);

  [[nodiscard]] double uniform(double lo, double hi) { return rng_.uniform(lo, hi); }
  [[nodiscard]] bool chance(double p) { return rng_.uniform() < p; }
  [[nodiscard]] double sign() { return rng_.uniform() < 0.5 ? -1.0 : 1.0; }
  [[nodiscard]] double drawWidth() { return uniform(o_.corridor_min_m, o_.corridor_max_m); }
  /// Sign of a turn that brings the heading back towards the start's heading (most of the time).
  [[nodiscard]] double homingSign();

  void straight(double m) { legs_.back().straight_m += m; }
  /// Turn by `angle_rad` (left > 0) into a new leg of width `next_width_m`; widens both legs if
  /// the turn's arc would leave less than the required clearance.
  void turn(double angle_rad, double next_width_m);
  /// The width a corridor needs so an arc of the route's radius through a turn of `angle_rad`
  /// keeps the required clearance from the inner corner.
  [[nodiscard]] double widthForTurn(double angle_rad) const;
  [[nodiscard]] double tangentLength(double angle_rad) const;
  [[nodiscard]] double radius() const { return o_.min_turn_radius_m * o_.turn_radius_factor; }

  /// Append class `c` to the route; `variant` >= 0 picks the class's variant (the primary
  /// class: seeds cycle through them), -1 draws it.
  void addClass(WorldClass c, int variant = -1);

  std::vector<Leg> legs_;
  std::vector<double> turns_;
  std::vector<Attachment> attachments_;
  std::vector<std::string> tags_;
  std::vector<std::string> notes_;  ///< for the description
  double start_back_m_ = 0.0;        ///< corridor behind the start beyond the default (a ring round the start)

 private:
  void addTurnClass(int variant);
  void addDogleg();
  void addWideS();
  void addRoom();
  void addDeadEnd();
  void addTJunction();
  void addLoop(int variant);

  core::Rng& rng_;
  const GeneratorOptions& o_;
  double heading_ = 0.0;
};

}  // namespace aerobat::worlds::detail
