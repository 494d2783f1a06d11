#include "aerobat/planning/exit_heading.hpp"

#include <cmath>
#include <limits>

#include "aerobat/core/rotation.hpp"

namespace aerobat::planning {

double freeRayLength(const mapping::DistanceField2D& field, const Eigen::Vector2d& p_W, double heading_rad,
                     double radius_m, double max_m, double sample_m) {
  const Eigen::Vector2d dir(std::cos(heading_rad), std::sin(heading_rad));
  double free_m = 0.0;
  for (double s = 0.0; s <= max_m + 1e-9; s += sample_m) {
    if (!(field.distance(p_W + s * dir) >= radius_m)) return free_m;
    free_m = s;
  }
  return max_m;
}

double exitHeading(const mapping::DistanceField2D& field, const Eigen::Vector2d& p_W, double yaw_rad,
                   double radius_m, const ExitHeadingOptions& o) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (!(o.clear_m > 0.0) || !p_W.allFinite() || !std::isfinite(yaw_rad) || !(o.step_rad > 0.0) ||
      !(o.sample_m > 0.0)) {
    return kNaN;
  }
  const int k_max = static_cast<int>(std::floor(o.max_turn_rad / o.step_rad + 1e-9));
  double best_heading = yaw_rad;
  double best_free = -1.0;
  for (int k = 0; k <= k_max; ++k) {
    for (const int sign : {1, -1}) {
      if (k == 0 && sign < 0) continue;
      const double heading = yaw_rad + sign * k * o.step_rad;
      const double free_m = freeRayLength(field, p_W, heading, radius_m, o.clear_m, o.sample_m);
      if (free_m >= o.clear_m) return core::wrapAngle(heading);
      if (free_m > best_free) {
        best_free = free_m;
        best_heading = heading;
      }
    }
  }
  return core::wrapAngle(best_heading);
}

}  // namespace aerobat::planning
