#include "aerobat/model/trim.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <ceres/ceres.h>

#include "aerobat/model/fixed_wing_dynamics.hpp"

namespace aerobat::model {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxPitch = 1.45;           // keep clear of the Euler singularity at 90 deg
constexpr double kResidualTolerance = 1e-8;  // m/s^2 and rad/s^2
constexpr double kBoundMargin = 1e-9;        // a trim sitting on a bound is not a trim

/// The level-flight state and input for trim unknowns p = [theta, d_e, d_t].
template <typename T>
void levelFlight(const AirframeParams& a, double v, const T* p, core::StateVec<T>& x, core::InputVec<T>& u) {
  using std::cos;
  using std::sin;
  x.setZero();
  u.setZero();
  core::pitch(x) = p[0];
  core::deflections(x)[1] = p[1];  // elevator
  core::thrust(x) = p[2];
  core::velocity(x).x() = T(v) * cos(p[0]);
  core::velocity(x).z() = T(v) * sin(p[0]);
  core::throttle(u) = T(-a.propeller.a_t_per_s / a.propeller.b_t_N_per_s) * p[2];
}

struct TrimResidual {
  const FixedWingDynamics* dynamics;
  double airspeed;

  template <typename T>
  bool operator()(const T* p, T* r) const {
    core::StateVec<T> x;
    core::InputVec<T> u;
    levelFlight(dynamics->params(), airspeed, p, x, u);
    const core::StateVec<T> xd = dynamics->derivative<T>(x, u);
    r[0] = core::velocity(xd).x();
    r[1] = core::velocity(xd).z();
    r[2] = core::bodyRates(xd).y();
    return true;
  }
};

struct Attempt {
  double p[3];
  double residual;
};

Attempt solveFrom(const FixedWingDynamics& dyn, double airspeed, double alpha0, double thrust0) {
  const AirframeParams& a = dyn.params();
  Attempt at{{-alpha0, 0.0, thrust0}, 0.0};
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<TrimResidual, 3, 3>(new TrimResidual{&dyn, airspeed}), nullptr, at.p);
  problem.SetParameterLowerBound(at.p, 0, -kMaxPitch);
  problem.SetParameterUpperBound(at.p, 0, kMaxPitch);
  problem.SetParameterLowerBound(at.p, 1, -a.limits.deflection_max_rad[1]);
  problem.SetParameterUpperBound(at.p, 1, a.limits.deflection_max_rad[1]);
  const double k = -a.propeller.a_t_per_s / a.propeller.b_t_N_per_s;  // throttle per newton
  problem.SetParameterLowerBound(at.p, 2, a.limits.throttle_min / k);
  problem.SetParameterUpperBound(at.p, 2, a.limits.throttle_max / k);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-20;
  options.gradient_tolerance = 1e-20;
  options.parameter_tolerance = 1e-16;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  double r[3];
  TrimResidual{&dyn, airspeed}(at.p, r);
  at.residual = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  return at;
}

bool onBound(const AirframeParams& a, const double* p) {
  const double k = -a.propeller.a_t_per_s / a.propeller.b_t_N_per_s;
  const double de = a.limits.deflection_max_rad[1];
  return std::abs(p[0]) > kMaxPitch - kBoundMargin || std::abs(p[1]) > de - kBoundMargin ||
         p[2] < a.limits.throttle_min / k + kBoundMargin || p[2] > a.limits.throttle_max / k - kBoundMargin;
}

}  // namespace

core::StateVector TrimResult::stateAt(const Eigen::Vector3d& p_W, double yaw_rad) const {
  core::StateVector s = x;
  core::position(s) = p_W;
  core::yaw(s) = core::wrapAngle(yaw_rad);
  return s;
}

TrimResult trimLevelFlight(const AirframeParams& params, double airspeed_mps) {
  TrimResult out;
  out.airframe = params.name;
  out.airspeed_mps = airspeed_mps;
  if (!(airspeed_mps > 0.0) || !std::isfinite(airspeed_mps)) {
    out.message = "airspeed must be a positive number";
    return out;
  }
  const FixedWingDynamics dyn(params);
  const double thrust0 = 0.3 * params.propeller.maxThrust_N();
  bool found = false;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Attempt best{{0.0, 0.0, 0.0}, kInf};
  Attempt closest{{0.0, 0.0, 0.0}, kInf};  // for the failure report
  for (const double alpha0 : {0.05, 0.15, 0.3, 0.5, 0.75, 1.0, 1.3}) {
    const Attempt at = solveFrom(dyn, airspeed_mps, alpha0, thrust0);
    if (at.residual < closest.residual) closest = at;
    if (at.residual > kResidualTolerance || onBound(params, at.p)) continue;
    if (!found || std::abs(at.p[0]) < std::abs(best.p[0]) - 1e-9) best = at;
    found = true;
  }
  const Attempt& use = found ? best : closest;
  levelFlight(params, airspeed_mps, use.p, out.x, out.u);
  out.pitch_rad = use.p[0];
  out.angle_of_attack_rad = -use.p[0];
  out.elevator_rad = use.p[1];
  out.thrust_N = use.p[2];
  out.throttle = core::throttle(out.u);
  const core::StateVector xd = dyn.derivative<double>(out.x, out.u);
  out.residual_norm = xd.tail<core::kStateDim - 3>().norm();
  out.success = found && out.residual_norm < kResidualTolerance;
  if (out.success) {
    out.message = "ok";
  } else {
    std::ostringstream os;
    os << "no level-flight trim at " << airspeed_mps << " m/s within the limits (elevator ±"
       << params.limits.deflection_max_rad[1] << " rad, throttle [" << params.limits.throttle_min << ", "
       << params.limits.throttle_max << "], |pitch| <= " << kMaxPitch << " rad); best residual "
       << closest.residual;
    out.message = os.str();
  }
  return out;
}

std::string formatTrim(const TrimResult& t) {
  std::ostringstream os;
  const double deg = 180.0 / kPi;
  os << std::fixed << std::setprecision(4);
  os << "level-flight trim of " << t.airframe << " at " << t.airspeed_mps
     << " m/s: " << (t.success ? "ok" : "FAILED: " + t.message) << "\n"
     << "  pitch            " << std::setw(9) << t.pitch_rad << " rad (" << std::setw(8) << t.pitch_rad * deg
     << " deg; negative = nose up)\n"
     << "  angle of attack  " << std::setw(9) << t.angle_of_attack_rad << " rad (" << std::setw(8)
     << t.angle_of_attack_rad * deg << " deg)\n"
     << "  elevator         " << std::setw(9) << t.elevator_rad << " rad (" << std::setw(8)
     << t.elevator_rad * deg << " deg; negative = trailing edge up)\n"
     << "  throttle         " << std::setw(9) << t.throttle << "\n"
     << "  thrust           " << std::setw(9) << t.thrust_N << " N\n"
     << std::scientific << std::setprecision(2) << "  residual         " << t.residual_norm << "\n";
  return os.str();
}

}  // namespace aerobat::model
