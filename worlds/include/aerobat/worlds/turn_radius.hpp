#pragma once
/// \file turn_radius.hpp
/// The smallest radius an airframe can hold in a sustained, level, coordinated turn at a given
/// airspeed: the bound a generated world's path must respect at `start.speed`.
///
/// Bank-limited: r = v² / (g tan φ_max), with cos φ_max = 1 / n_max. n_max is the largest
/// load factor the flat-plate model (thesis eq. 3.1–3.2) gives at airspeed v with full thrust
/// and no surface deflection, over angles of attack at which full thrust still balances the
/// drag (a sustained turn: the speed does not bleed away). Moments are not balanced (the
/// elevator that would hold the angle of attack is not modelled), so this is a lower bound of
/// the true sustained radius; `floor_m` lets a caller add its own margin.

#include "aerobat/model/airframe.hpp"

namespace aerobat::worlds {

/// What minTurnRadius found.
struct TurnRadius {
  double radius_m = 0.0;              ///< the radius used: max(bank-limited radius, floor)
  double bank_limited_radius_m = 0.0; ///< v² / (g tan φ_max)
  double load_factor = 1.0;           ///< n_max
  double bank_rad = 0.0;              ///< φ_max
  double angle_of_attack_rad = 0.0;   ///< where n_max was found
};

/// The sustained-turn radius of `airframe` at `speed_mps`. Throws core::ConfigError when the
/// airframe cannot turn level at that speed (n_max ≤ 1).
[[nodiscard]] TurnRadius minTurnRadius(const model::AirframeParams& airframe, double speed_mps, double floor_m = 0.0);

}  // namespace aerobat::worlds
