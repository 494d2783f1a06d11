#include "aerobat/planning/visibility_options.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace aerobat::planning {

namespace {

constexpr double kMaxWeight = 1e6;
constexpr double kMaxWindowS = 60.0;
constexpr long kMaxFeatures = 4096;
constexpr long kMaxIterations = 10000;

void requirePositive(const core::ConfigNode& node, const std::string& key, double v) {
  if (!(v > 0.0)) {
    std::ostringstream os;
    os << "value " << v << " must be > 0";
    node.fail(key, os.str());
  }
}

}  // namespace

VisibilityOptions VisibilityOptions::fromConfig(const core::ConfigNode& planner) {
  const VisibilityOptions d;
  if (planner.has("visibility_cost") && planner.has("visibility")) {
    planner.fail("visibility_cost",
                 "give either planner.visibility_cost (shorthand) or planner.visibility {enabled, weight, ...}, "
                 "not both");
  }
  VisibilityOptions o;
  if (planner.has("visibility_cost")) {
    const double w = planner.getNumber("visibility_cost", 0.0, 0.0, kMaxWeight);
    o.enabled = w > 0.0;
    if (o.enabled) o.weight = w;
    return o;
  }
  const core::ConfigNode v = planner.child("visibility");
  o.enabled = v.get<bool>("enabled", d.enabled);
  o.weight = v.getNumber("weight", d.weight, 0.0, kMaxWeight);
  requirePositive(v, "weight", o.weight);
  o.theta_max_rad = v.getNumber("theta_max_rad", d.theta_max_rad, 0.0, std::numbers::pi);
  requirePositive(v, "theta_max_rad", o.theta_max_rad);
  o.window_s = v.getNumber("window_s", d.window_s, 0.0, kMaxWindowS);
  o.max_features = static_cast<int>(v.getInt("max_features", d.max_features, 1, kMaxFeatures));
  o.max_iterations = static_cast<int>(v.getInt("max_iterations", d.max_iterations, 0, kMaxIterations));
  o.max_ms = v.getNumber("max_ms", d.max_ms, 0.0, 60'000.0);
  o.speed_band_mps = v.getNumber("speed_band_mps", d.speed_band_mps, 0.0, 100.0);
  return o;
}

void VisibilityOptions::validate() const {
  auto fail = [](const std::string& what) { throw core::ConfigError("visibility options: " + what); };
  if (!(weight > 0.0 && weight <= kMaxWeight)) fail("weight must be in (0, 1e6]");
  if (!(theta_max_rad > 0.0 && theta_max_rad <= std::numbers::pi)) fail("theta_max_rad must be in (0, pi]");
  if (!(window_s >= 0.0 && window_s <= kMaxWindowS)) fail("window_s must be in [0, 60] s");
  if (max_features < 1 || max_features > kMaxFeatures) fail("max_features must be in [1, 4096]");
  if (max_iterations < 0 || max_iterations > kMaxIterations) fail("max_iterations must be in [0, 10000]");
  if (!(speed_band_mps >= 0.0 && speed_band_mps <= 100.0)) fail("speed_band_mps must be in [0, 100]");
  if (!(max_ms >= 0.0 && max_ms <= 60'000.0)) fail("max_ms must be in [0, 60000]");
}

std::string VisibilityOptions::describe() const {
  std::ostringstream os;
  os << "visibility cost (thesis eq. 5.1-5.2): ";
  if (!enabled) {
    os << "off\n";
    return os.str();
  }
  os << "on, weight " << weight << ", theta_max " << theta_max_rad << " rad, features of the last " << window_s
     << " s, at most " << max_features << " per knot, " << max_iterations
     << " iterations after the first feasible one (real time: at most " << max_ms << " ms), timing hold ";
  if (speed_band_mps > 0.0) {
    os << "+-" << speed_band_mps << " m/s\n";
  } else {
    os << "off\n";
  }
  return os.str();
}

}  // namespace aerobat::planning
