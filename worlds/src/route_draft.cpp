#include "route_draft.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace aerobat::worlds::detail {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kWidthMargin_m = 0.3;  ///< on top of widthForTurn: the raster's cells

std::string degrees(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f°", std::abs(rad) / kDeg);
  return buf;
}
const char* side(double s) { return s > 0 ? "left" : "right"; }

}  // namespace

RouteDraft::RouteDraft(core::Rng& rng, const GeneratorOptions& o) : rng_(rng), o_(o) {
  // A narrow first corridor a quarter of the time, so the narrowest widths are always drawn.
  const double w = rng_.uniform() < 0.25 ? uniform(o_.corridor_min_m, o_.corridor_min_m + 0.2) : drawWidth();
  legs_.push_back({uniform(4.0, 7.0), w});
}

double RouteDraft::homingSign() {
  const double toward = heading_ > 1e-9 ? -1.0 : heading_ < -1e-9 ? 1.0 : sign();
  return chance(0.75) ? toward : -toward;
}

double RouteDraft::tangentLength(double angle_rad) const { return radius() * std::tan(0.5 * std::abs(angle_rad)); }

double RouteDraft::widthForTurn(double angle_rad) const {
  // The arc's midpoint passes the inner corner at R - (R - w/2) / cos(θ/2) (0 < θ < π).
  const double r = radius();
  const double c = o_.required_clearance_m;
  const double half = r - (r - c) * std::cos(0.5 * std::abs(angle_rad));
  return 2.0 * std::max(half, c) + kWidthMargin_m;
}

void RouteDraft::turn(double angle_rad, double next_width_m) {
  const double need = widthForTurn(angle_rad);
  legs_.back().width_m = std::max(legs_.back().width_m, need);
  turns_.push_back(angle_rad);
  legs_.push_back({0.0, std::max(next_width_m, need)});
  heading_ += angle_rad;
}

void RouteDraft::addClass(WorldClass c, int variant) {
  tags_.emplace_back(worldClassTag(c));
  switch (c) {
    case WorldClass::kTurn: addTurnClass(variant); break;
    case WorldClass::kDogleg45: addDogleg(); break;
    case WorldClass::kWideS: addWideS(); break;
    case WorldClass::kRoom: addRoom(); break;
    case WorldClass::kDeadEnd: addDeadEnd(); break;
    case WorldClass::kTJunction: addTJunction(); break;
    case WorldClass::kLoop: addLoop(variant); break;
  }
}

void RouteDraft::addTurnClass(int variant) {
  // Three bands of turn angle (30-60°, 60-105°, 105-135° with the default limits), the band
  // given by `variant` when it is >= 0, else drawn.
  const double lo = o_.turn_min_rad, hi = o_.turn_max_rad;
  const double bands[4] = {lo, lo + (hi - lo) * 30.0 / 105.0, lo + (hi - lo) * 75.0 / 105.0, hi};
  const int band = variant >= 0 ? variant % 3 : std::min(2, static_cast<int>(uniform(0.0, 3.0)));
  const double a = homingSign() * uniform(bands[band], bands[band + 1]);
  straight(uniform(3.0, 6.0));
  turn(a, drawWidth());
  std::string note = "turn " + degrees(a) + " " + side(a);
  if (chance(0.35)) {  // the corridor runs on past the corner (the thesis hallway's dead ends)
    Attachment at;
    at.kind = AttachKind::kOverrun;
    at.index = static_cast<int>(turns_.size()) - 1;
    at.length_m = uniform(2.5, 6.0);
    attachments_.push_back(at);
    tags_.emplace_back("dead_end");
    note += " with the corridor running on past it";
  }
  notes_.push_back(note);
  straight(uniform(3.0, 6.0));
}

void RouteDraft::addDogleg() {
  const double s = sign();
  straight(uniform(3.0, 5.0));
  turn(s * 45.0 * kDeg, legs_.back().width_m);
  straight(uniform(1.0, 4.0));
  turn(-s * 45.0 * kDeg, drawWidth());
  straight(uniform(3.0, 5.0));
  notes_.push_back(std::string("45° dogleg ") + side(s));
}

void RouteDraft::addWideS() {
  const double s = sign();
  const double a = uniform(60.0, 90.0) * kDeg;
  legs_.back().width_m = std::max(legs_.back().width_m, uniform(4.0, o_.corridor_max_m));
  straight(uniform(3.0, 5.0));
  turn(s * a, uniform(4.0, o_.corridor_max_m));
  straight(uniform(3.0, 7.0));
  turn(-s * a, uniform(4.0, o_.corridor_max_m));
  straight(uniform(3.0, 5.0));
  notes_.push_back("wide S " + degrees(a) + " " + side(s) + " then " + side(-s));
}

void RouteDraft::addRoom() {
  const double s = sign();  // the exit's side
  Attachment room;
  room.kind = AttachKind::kRoom;
  room.back_m = uniform(4.0, 8.0);
  room.exit_side_m = uniform(radius() + 1.5, radius() + 4.0);
  room.other_side_m = uniform(3.0, 6.0);
  room.ahead_m = uniform(o_.corridor_max_m / 2 + 3.0, 8.0);
  const double t = tangentLength(90.0 * kDeg);
  // The corridor in runs at least 3 m before the room's wall.
  straight(std::max(3.0, room.back_m - t + 3.0));
  turn(s * 90.0 * kDeg, drawWidth());
  room.index = static_cast<int>(turns_.size()) - 1;
  // Pillars (x along the line in, y towards the exit, half size): the first stands in the line
  // of flight, past the turn, where a vehicle flying on towards the goal would meet it.
  const double p0 = uniform(0.25, 0.5);
  room.pillars.emplace_back(uniform(p0 + 0.8, std::max(p0 + 0.8, room.ahead_m - p0 - 1.2)), 0.0, p0);
  const int more = static_cast<int>(uniform(1.0, 4.0));
  for (int k = 0; k < more; ++k) {
    const double h = uniform(0.2, 0.5);
    room.pillars.emplace_back(uniform(-room.back_m + 1.0 + h, room.ahead_m - 1.0 - h),
                              uniform(-room.other_side_m + 1.0 + h, room.exit_side_m - 1.0 - h), h);
  }
  attachments_.push_back(room);
  tags_.emplace_back("pillar_in_line");
  // Out of the side exit, then back to the old heading: the goal lies beyond the room's far
  // wall, not through its exit.
  straight(std::max(2.0, room.exit_side_m + o_.corridor_max_m / 2 + o_.wall_min_m + 0.5 - 2 * t));
  turn(-s * 90.0 * kDeg, drawWidth());
  straight(uniform(3.0, 6.0));
  notes_.push_back("room with " + std::to_string(room.pillars.size()) + " pillars, exit on the " + side(s));
}

void RouteDraft::addDeadEnd() {
  Attachment b;
  b.kind = AttachKind::kBranch;
  b.index = static_cast<int>(legs_.size()) - 1;
  b.angle_rad = sign() * uniform(45.0, 135.0) * kDeg;
  b.length_m = uniform(3.0, 8.0);
  b.width_m = uniform(o_.corridor_min_m, 4.0);
  // The branch leaves from the middle of a straight long enough for its mouth.
  const double mouth = b.width_m / std::sin(std::abs(b.angle_rad)) + legs_.back().width_m;
  straight(std::max(uniform(6.0, 10.0), mouth + 3.0));
  attachments_.push_back(b);
  notes_.push_back("dead-end branch " + degrees(b.angle_rad) + " " + side(b.angle_rad));
  straight(uniform(2.0, 4.0));
}

void RouteDraft::addTJunction() {
  const double s = homingSign();
  straight(uniform(4.0, 6.0));
  turn(s * 90.0 * kDeg, drawWidth());
  Attachment arm;
  arm.kind = AttachKind::kTArm;
  arm.index = static_cast<int>(turns_.size()) - 1;
  arm.length_m = uniform(3.0, 7.0);
  attachments_.push_back(arm);
  notes_.push_back(std::string("T-junction, route turns ") + side(s));
  straight(uniform(3.0, 6.0));
}

void RouteDraft::addLoop(int variant) {
  const double s = sign();
  const bool first = turns_.empty() && attachments_.empty();
  if ((variant >= 0 ? variant % 2 == 1 : chance(0.5))) {
    // The route's straight is one side of a ring, a bump round a block the other. As the first
    // class the ring closes behind the start: the way back also leads on (the circuit's trap).
    Attachment bump;
    bump.kind = AttachKind::kBump;
    bump.index = static_cast<int>(legs_.size()) - 1;
    bump.angle_rad = s;
    bump.width_m = drawWidth();
    const double w = legs_.back().width_m;
    bump.offset_m = uniform(0.0, 3.0) + w / 2 + bump.width_m / 2 + o_.wall_min_m + 0.3;
    bump.length_m = uniform(8.0, 14.0);
    const double before = turns_.empty() ? 0.0 : tangentLength(turns_.back());
    if (first) {
      bump.along_m = -uniform(1.0, 3.0) - bump.width_m / 2;
      start_back_m_ = -bump.along_m + bump.width_m / 2;
      tags_.emplace_back("loop_at_start");
    } else {
      bump.along_m = before + legs_.back().straight_m + bump.width_m / 2 + 0.5;
    }
    const double end = bump.along_m + bump.length_m + bump.width_m / 2 + 0.5 - before;
    straight(std::max(0.0, end - legs_.back().straight_m));
    attachments_.push_back(bump);
    notes_.push_back(std::string(first ? "ring round the start" : "loop") + ", the other way round a block on the " +
                     side(s));
    straight(uniform(3.0, 6.0));
    return;
  }
  // Round a block: out to the side, along, and back onto the line; the line itself (the chord)
  // is carved too, so both ways join.
  const double t = tangentLength(90.0 * kDeg);
  const double w = legs_.back().width_m;
  straight(uniform(2.0, 4.0));
  turn(s * 90.0 * kDeg, drawWidth());
  Attachment chord;
  chord.kind = AttachKind::kChord;
  chord.index = static_cast<int>(turns_.size()) - 1;
  straight(std::max(0.5, w / 2 + o_.corridor_max_m / 2 + o_.wall_min_m + 0.5 - 2 * t));
  turn(-s * 90.0 * kDeg, drawWidth());
  straight(uniform(3.0, 8.0));
  turn(-s * 90.0 * kDeg, legs_[legs_.size() - 2].width_m);
  straight(legs_[legs_.size() - 3].straight_m);
  turn(s * 90.0 * kDeg, drawWidth());
  attachments_.push_back(chord);
  notes_.push_back(std::string("loop round a block on the ") + side(s));
  straight(uniform(3.0, 6.0));
}

}  // namespace aerobat::worlds::detail
