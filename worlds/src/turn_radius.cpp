#include "aerobat/worlds/turn_radius.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "aerobat/core/config.hpp"
#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/model/fixed_wing_dynamics.hpp"

namespace aerobat::worlds {

TurnRadius minTurnRadius(const model::AirframeParams& airframe, double speed_mps, double floor_m) {
  const model::FixedWingDynamics dyn(airframe);
  const double weight_N = airframe.mass_kg * model::kGravity_mps2;
  TurnRadius best;
  // Angles of attack 0–45° (past 45° a flat plate loses lift) in 0.1° steps.
  for (int k = 0; k <= 450; ++k) {
    const double alpha = k * (M_PI / 1800.0);
    core::StateVector x = core::StateVector::Zero();
    x[core::sx::kThrust] = airframe.propeller.maxThrust_N();
    x[core::sx::kVel + 0] = speed_mps * std::cos(alpha);
    x[core::sx::kVel + 2] = -speed_mps * std::sin(alpha);
    const core::InputVector u = core::InputVector::Zero();
    const model::ForcesAndMoments f = dyn.forcesAndMoments(x, u);
    const Eigen::Vector3d push_B = f.aero_B + f.thrust_B + f.drag_B;
    const Eigen::Vector3d along_B(std::cos(alpha), 0.0, -std::sin(alpha));  // the velocity's direction
    const Eigen::Vector3d lift_dir_B(std::sin(alpha), 0.0, std::cos(alpha));
    if (push_B.dot(along_B) < 0.0) continue;  // full thrust no longer holds the speed
    const double n = push_B.dot(lift_dir_B) / weight_N;
    if (n > best.load_factor) {
      best.load_factor = n;
      best.angle_of_attack_rad = alpha;
    }
  }
  if (!(best.load_factor > 1.0 + 1e-6)) {
    std::ostringstream os;
    os << "airframe '" << airframe.name << "' cannot hold a level turn at " << speed_mps << " m/s";
    throw core::ConfigError(os.str());
  }
  best.bank_rad = std::acos(1.0 / best.load_factor);
  best.bank_limited_radius_m = speed_mps * speed_mps / (model::kGravity_mps2 * std::tan(best.bank_rad));
  best.radius_m = std::max(best.bank_limited_radius_m, floor_m);
  return best;
}

}  // namespace aerobat::worlds
