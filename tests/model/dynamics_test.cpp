#include "aerobat/model/fixed_wing_dynamics.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "aerobat/core/random.hpp"
#include "aerobat/core/rotation.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/integrator.hpp"

namespace aerobat::model {
namespace {

using core::InputVector;
using core::StateVector;
namespace sx = core::sx;
namespace su = core::su;

constexpr double kPi = 3.14159265358979323846;

std::filesystem::path sourceDir() {
  if (const char* env = std::getenv("AEROBAT_SOURCE_DIR")) return env;
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
}

const AirframeParams& edge540() {
  static const AirframeParams a = loadAirframe(sourceDir() / "config/airframes/edge540.yaml");
  return a;
}

/// Level attitude, airspeed `v` at angle of attack `alpha` and sideslip `beta` (body axes,
/// z up: a positive angle of attack has the air coming from below, v_z < 0).
StateVector flowState(double v, double alpha, double beta) {
  StateVector x = StateVector::Zero();
  x[sx::kVel + 0] = v * std::cos(alpha) * std::cos(beta);
  x[sx::kVel + 1] = v * std::sin(beta);
  x[sx::kVel + 2] = -v * std::sin(alpha) * std::cos(beta);
  return x;
}

StateVector randomState(core::Rng& rng, const AirframeParams& a) {
  StateVector x;
  x.segment<3>(sx::kPos) = Eigen::Vector3d(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0, 3));
  x.segment<3>(sx::kEuler) = Eigen::Vector3d(rng.uniform(-3, 3), rng.uniform(-1.2, 1.2), rng.uniform(-3, 3));
  for (int i = 0; i < 3; ++i) {
    const double lim = a.limits.deflection_max_rad[i];
    x[sx::kDefl + i] = rng.uniform(-lim, lim);
  }
  x[sx::kThrust] = rng.uniform(0.0, a.propeller.maxThrust_N());
  // Any direction of flight: high angle of attack, sideslip and backwards flow included.
  const double speed = rng.uniform(1.0, 12.0);
  const double alpha = rng.uniform(-kPi, kPi);
  const double beta = rng.uniform(-1.4, 1.4);
  x.segment<3>(sx::kVel) = flowState(speed, alpha, beta).segment<3>(sx::kVel);
  x.segment<3>(sx::kOmega) = Eigen::Vector3d(rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-4, 4));
  return x;
}

InputVector randomInput(core::Rng& rng) {
  return InputVector(rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(0, 1));
}

/// Autodiff Jacobians [df/dx, df/du] through derivative<Jet<double, 20>>.
Eigen::Matrix<double, 16, 20> jetJacobian(const FixedWingDynamics& dyn, const StateVector& x,
                                          const InputVector& u, const Eigen::Vector3d& wind_W) {
  using Jet = ceres::Jet<double, 20>;
  core::StateVec<Jet> xj;
  core::InputVec<Jet> uj;
  for (int i = 0; i < 16; ++i) xj[i] = Jet(x[i], i);
  for (int i = 0; i < 4; ++i) uj[i] = Jet(u[i], 16 + i);
  const core::Vec3<Jet> wj = wind_W.cast<Jet>();
  const core::StateVec<Jet> f = dyn.derivative<Jet>(xj, uj, wj);
  const StateVector value = dyn.derivative<double>(x, u, wind_W);
  Eigen::Matrix<double, 16, 20> jac;
  for (int i = 0; i < 16; ++i) {
    jac.row(i) = f[i].v.transpose();
    EXPECT_NEAR(f[i].a, value[i], 1e-12 * (1.0 + std::abs(value[i])));
  }
  return jac;
}

Eigen::Matrix<double, 16, 20> centralDifferences(const FixedWingDynamics& dyn, const StateVector& x,
                                                 const InputVector& u, const Eigen::Vector3d& wind_W) {
  Eigen::Matrix<double, 16, 20> jac;
  for (int j = 0; j < 20; ++j) {
    StateVector xp = x, xm = x;
    InputVector up = u, um = u;
    double h;
    if (j < 16) {
      h = 1e-6 * std::max(1.0, std::abs(x[j]));
      xp[j] += h;
      xm[j] -= h;
    } else {
      h = 1e-6 * std::max(1.0, std::abs(u[j - 16]));
      up[j - 16] += h;
      um[j - 16] -= h;
    }
    jac.col(j) =
        (dyn.derivative<double>(xp, up, wind_W) - dyn.derivative<double>(xm, um, wind_W)) / (2.0 * h);
  }
  return jac;
}

TEST(FixedWingDynamics, AutodiffJacobianMatchesCentralDifferences) {
  const FixedWingDynamics dyn(edge540());
  core::Rng rng(42);
  int high_alpha = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const StateVector x = randomState(rng, edge540());
    const InputVector u = randomInput(rng);
    const Eigen::Vector3d wind_W(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 1));
    const Eigen::Vector3d v = x.segment<3>(sx::kVel);
    if (std::abs(std::atan2(-v.z(), v.x())) > 0.7) ++high_alpha;
    const auto ad = jetJacobian(dyn, x, u, wind_W);
    const auto fd = centralDifferences(dyn, x, u, wind_W);
    ASSERT_TRUE(ad.allFinite());
    for (int i = 0; i < 16; ++i) {
      for (int j = 0; j < 20; ++j) {
        EXPECT_NEAR(ad(i, j), fd(i, j), 1e-5 * (1.0 + std::abs(ad(i, j))))
            << "trial " << trial << " d f[" << i << "] / d " << (j < 16 ? "x[" : "u[")
            << (j < 16 ? j : j - 16) << "]";
      }
    }
  }
  EXPECT_GE(high_alpha, 10);  // the sample really covers post-stall flow
}

TEST(FixedWingDynamics, JacobianIsFiniteAtZeroAirspeed) {
  // The hover / free-fall corner: sqrt(|v|^2) must not give infinite derivatives.
  const FixedWingDynamics dyn(edge540());
  StateVector x = StateVector::Zero();
  const InputVector u = InputVector::Zero();
  EXPECT_TRUE(jetJacobian(dyn, x, u, Eigen::Vector3d::Zero()).allFinite());
  x[sx::kThrust] = 1.0;  // prop wash but no flight speed
  EXPECT_TRUE(jetJacobian(dyn, x, u, Eigen::Vector3d::Zero()).allFinite());
}

TEST(FixedWingDynamics, FreeFallAcceleratesAtG) {
  const FixedWingDynamics dyn(edge540());
  core::Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    StateVector x = StateVector::Zero();
    x.segment<3>(sx::kEuler) =
        Eigen::Vector3d(rng.uniform(-3, 3), rng.uniform(-1.4, 1.4), rng.uniform(-3, 3));
    const StateVector xd = dyn.derivative<double>(x, InputVector::Zero());
    const Eigen::Matrix3d R_BtoW = core::eulerToRotation<double>(x.segment<3>(sx::kEuler));
    const Eigen::Vector3d a_W = R_BtoW * xd.segment<3>(sx::kVel);
    EXPECT_NEAR((a_W - Eigen::Vector3d(0, 0, -kGravity_mps2)).norm(), 0.0, 1e-9);
    EXPECT_NEAR(xd.segment<3>(sx::kOmega).norm(), 0.0, 1e-9);
    EXPECT_NEAR(xd.segment<3>(sx::kPos).norm(), 0.0, 1e-15);
    EXPECT_NEAR(dyn.specificForce_B(x, InputVector::Zero()).norm(), 0.0, 1e-9);
    const ForcesAndMoments fm = dyn.forcesAndMoments(x, InputVector::Zero());
    EXPECT_NEAR(fm.moment_B.norm(), 0.0, 1e-12);
    EXPECT_NEAR((fm.force_B - fm.gravity_B).norm(), 0.0, 1e-9);
  }
}

TEST(FixedWingDynamics, SymmetricFlightHasNoSideForceRollOrYawMoment) {
  const FixedWingDynamics dyn(edge540());
  for (double alpha = -1.0; alpha <= 3.0; alpha += 0.25) {
    for (const double thrust : {0.0, 1.2}) {
      StateVector x = flowState(6.0, alpha, 0.0);
      x[sx::kEuler + 1] = -0.2;
      x[sx::kDefl + 1] = -0.3;  // elevator: symmetric
      x[sx::kThrust] = thrust;
      x[sx::kOmega + 1] = 0.8;  // pitch rate: symmetric
      const InputVector u(0.0, 2.0, 0.0, 0.5);
      const ForcesAndMoments fm = dyn.forcesAndMoments(x, u);
      EXPECT_NEAR(fm.aero_B.y(), 0.0, 1e-12) << "alpha " << alpha;
      EXPECT_NEAR(fm.moment_B.x(), 0.0, 1e-12) << "alpha " << alpha;
      EXPECT_NEAR(fm.moment_B.z(), 0.0, 1e-12) << "alpha " << alpha;
    }
  }
}

TEST(FixedWingDynamics, AngleOfAttackAndSideslipSweepsStayFinite) {
  const FixedWingDynamics dyn(edge540());
  double peak_fz = 0.0;
  double peak_alpha_deg = -1.0;
  for (int deg = 0; deg <= 180; ++deg) {
    const double alpha = deg * kPi / 180.0;
    const StateVector x = flowState(6.0, alpha, 0.0);
    const ForcesAndMoments fm = dyn.forcesAndMoments(x, InputVector::Zero());
    ASSERT_TRUE(fm.force_B.allFinite() && fm.moment_B.allFinite()) << "alpha " << deg;
    ASSERT_TRUE(dyn.derivative<double>(x, InputVector::Zero()).allFinite()) << "alpha " << deg;
    // Every horizontal plate pushes along +z when the air comes from below.
    EXPECT_GE(fm.aero_B.z(), -1e-12);
    if (fm.aero_B.z() > peak_fz) {
      peak_fz = fm.aero_B.z();
      peak_alpha_deg = deg;
    }
  }
  EXPECT_NEAR(peak_alpha_deg, 90.0, 2.0);  // flat plate: C_n = 2 sin(alpha) peaks at 90 deg
  for (int deg = -180; deg <= 180; ++deg) {
    for (const double alpha : {0.1, 0.8, 1.6}) {
      StateVector x = flowState(6.0, alpha, deg * kPi / 180.0);
      x[sx::kThrust] = 1.0;
      x[sx::kDefl + 2] = 0.4;
      const ForcesAndMoments fm = dyn.forcesAndMoments(x, InputVector::Zero());
      ASSERT_TRUE(fm.force_B.allFinite() && fm.moment_B.allFinite()) << "beta " << deg;
    }
  }
}

TEST(FixedWingDynamics, SinglePlateNormalForceIsTwoSinAlpha) {
  // One plate at the centre of mass: |f| = 1/2 * 2 sin(alpha) * rho |v|^2 S along the normal.
  AirframeParams a = edge540();
  FlatPlateSurface plate;
  plate.name = "plate";
  plate.area_m2 = 0.1;
  a.surfaces = {plate};
  const FixedWingDynamics dyn(a);
  const double v = 7.0;
  for (int deg = -170; deg <= 180; deg += 10) {
    const double alpha = deg * kPi / 180.0;
    const ForcesAndMoments fm = dyn.forcesAndMoments(flowState(v, alpha, 0.0), InputVector::Zero());
    const double expected = 0.5 * (2.0 * std::sin(alpha)) * a.air_density_kg_m3 * v * v * plate.area_m2;
    EXPECT_NEAR(fm.aero_B.z(), expected, 1e-9) << "alpha " << deg;
    EXPECT_NEAR(fm.aero_B.x(), 0.0, 1e-12);
    EXPECT_NEAR(fm.aero_B.y(), 0.0, 1e-12);
  }
}

TEST(FixedWingDynamics, ControlSurfaceMatchesHandWorkedEquation32) {
  // One elevator-like flap: hinge 1 m behind the c.g., centre of pressure l_s = 0.2 m further
  // aft, undeflected, pitching at q while swinging at delta_dot, in prop wash.
  AirframeParams a = edge540();
  a.propeller.r_B.setZero();
  FlatPlateSurface flap;
  flap.name = "flap";
  flap.area_m2 = 0.05;
  flap.r_hinge_B = Eigen::Vector3d(-1.0, 0.0, 0.0);
  flap.hinge_to_cp_m = 0.2;
  flap.channel = DeflectionChannel::kElevator;
  flap.backwash_gain = 0.5;
  a.surfaces = {flap};
  const FixedWingDynamics dyn(a);
  const double v = 6.0, q = 0.7, rate = 2.0, thrust = 0.5;
  StateVector x = StateVector::Zero();
  x[sx::kVel] = v;
  x[sx::kOmega + 1] = q;
  x[sx::kThrust] = thrust;
  const InputVector u(0.0, rate, 0.0, 0.0);
  const double rho = a.air_density_kg_m3;
  const double v_bw = std::sqrt(v * v + 2.0 * thrust / (rho * a.propeller.disk_area_m2)) - v;
  // v_cp = v + w x r_cp + gamma v_bw e_x - l_s delta_dot n, with r_cp = (-1.2, 0, 0), n = e_z.
  const Eigen::Vector3d v_cp(v + 0.5 * v_bw, 0.0, 1.2 * q - 0.2 * rate);
  const double f_z = -rho * flap.area_m2 * v_cp.norm() * v_cp.z();
  const ForcesAndMoments fm = dyn.forcesAndMoments(x, u);
  EXPECT_NEAR(fm.aero_B.z(), f_z, 1e-9);
  EXPECT_NEAR(fm.aero_B.x(), 0.0, 1e-12);
  EXPECT_NEAR(fm.moment_B.y(), 1.2 * f_z, 1e-9);  // (-1.2, 0, 0) x (0, 0, f_z)
  // Deflected by delta: the c.p. swings to r_h + l_s (-cos d, 0, -sin d) (trailing edge down).
  const double d = 0.4;
  x[sx::kDefl + 1] = d;
  const Eigen::Vector3d n(-std::sin(d), 0.0, std::cos(d));
  const Eigen::Vector3d r_cp(-1.0 - 0.2 * std::cos(d), 0.0, -0.2 * std::sin(d));
  const Eigen::Vector3d w(0.0, q, 0.0);
  const Eigen::Vector3d vd = Eigen::Vector3d(v + 0.5 * v_bw, 0.0, 0.0) + w.cross(r_cp) - 0.2 * rate * n;
  const Eigen::Vector3d f = -rho * flap.area_m2 * vd.norm() * vd.dot(n) * n;
  const ForcesAndMoments fd = dyn.forcesAndMoments(x, u);
  EXPECT_NEAR((fd.aero_B - f).norm(), 0.0, 1e-9);
  EXPECT_NEAR((fd.moment_B - r_cp.cross(f)).norm(), 0.0, 1e-9);
}

/// Moment change from a small positive deflection of channel `i` in cruise-like flight.
Eigen::Vector3d momentFromDeflection(const FixedWingDynamics& dyn, int i, double thrust, double speed) {
  StateVector x = flowState(speed, 0.15, 0.0);
  x[sx::kThrust] = thrust;
  const Eigen::Vector3d m0 = dyn.forcesAndMoments(x, InputVector::Zero()).moment_B;
  x[sx::kDefl + i] = 0.1;
  return dyn.forcesAndMoments(x, InputVector::Zero()).moment_B - m0;
}

TEST(FixedWingDynamics, ControlMomentSignsMatchTheHeader) {
  // airframe.hpp: d_a > 0 -> m_x < 0 (roll left), d_e > 0 -> m_y > 0 (nose down),
  // d_r > 0 -> m_z > 0 (nose left); each mainly about its own axis.
  const FixedWingDynamics dyn(edge540());
  for (const double speed : {4.0, 8.0}) {
    const Eigen::Vector3d da = momentFromDeflection(dyn, 0, 0.3, speed);
    const Eigen::Vector3d de = momentFromDeflection(dyn, 1, 0.3, speed);
    const Eigen::Vector3d dr = momentFromDeflection(dyn, 2, 0.3, speed);
    EXPECT_LT(da.x(), 0.0);
    EXPECT_GT(std::abs(da.x()), 3.0 * std::abs(da.y()));
    EXPECT_GT(de.y(), 0.0);
    EXPECT_NEAR(de.x(), 0.0, 1e-12);
    EXPECT_NEAR(de.z(), 0.0, 1e-12);
    EXPECT_GT(dr.z(), 0.0);
    EXPECT_GT(std::abs(dr.z()), std::abs(dr.y()));
  }
  // With no airspeed the prop wash alone still gives pitch authority (gamma_e = 0.3).
  const Eigen::Vector3d hover = momentFromDeflection(dyn, 1, 1.5, 1e-9);
  EXPECT_GT(hover.y(), 1e-4);
}

TEST(FixedWingDynamics, BodyRatesAreDamped) {
  // omega x r_h in eq. 3.2: rolling, pitching and yawing each meet an opposing moment.
  const FixedWingDynamics dyn(edge540());
  for (const double speed : {0.5, 6.0}) {
    const StateVector x0 = flowState(speed, 0.1, 0.0);
    const Eigen::Vector3d m0 = dyn.forcesAndMoments(x0, InputVector::Zero()).moment_B;
    for (int axis = 0; axis < 3; ++axis) {
      StateVector x = x0;
      x[sx::kOmega + axis] = 1.0;
      const Eigen::Vector3d dm = dyn.forcesAndMoments(x, InputVector::Zero()).moment_B - m0;
      EXPECT_LT(dm[axis], 0.0) << "axis " << axis << " at " << speed << " m/s";
    }
  }
}

TEST(FixedWingDynamics, SurfaceRateMotionIsResisted) {
  // The (R_s w + w_s) x r_s term of eq. 3.2: a flap swinging trailing edge down in still air
  // pushes the air down and is pushed up.
  const FixedWingDynamics dyn(edge540());
  const StateVector x = StateVector::Zero();
  const ForcesAndMoments fm = dyn.forcesAndMoments(x, InputVector(0.0, 5.0, 0.0, 0.0));
  EXPECT_GT(fm.aero_B.z(), 0.0);
  EXPECT_GT(fm.moment_B.y(), 0.0);  // up-force behind the c.g.: nose down
}

TEST(FixedWingDynamics, BackwashFollowsActuatorDisk) {
  const FixedWingDynamics dyn(edge540());
  const AirframeParams& a = dyn.params();
  StateVector x = flowState(5.0, 0.0, 0.0);
  x[sx::kThrust] = 0.8;
  const double vp = 5.0;
  const double expected =
      std::sqrt(vp * vp + 2.0 * 0.8 / (a.air_density_kg_m3 * a.propeller.disk_area_m2)) - vp;
  EXPECT_NEAR(dyn.forcesAndMoments(x, InputVector::Zero()).backwash_mps, expected, 1e-9);
  x[sx::kThrust] = 0.0;
  EXPECT_NEAR(dyn.forcesAndMoments(x, InputVector::Zero()).backwash_mps, 0.0, 1e-12);
}

TEST(FixedWingDynamics, WindEntersAsAirRelativeVelocity) {
  const FixedWingDynamics dyn(edge540());
  core::Rng rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    StateVector x = randomState(rng, edge540());
    const InputVector u = randomInput(rng);
    const Eigen::Matrix3d R_BtoW = core::eulerToRotation<double>(x.segment<3>(sx::kEuler));
    const Eigen::Vector3d wind_W(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1, 1));
    // Same air-relative velocity, once with wind and once without.
    StateVector still = x;
    still.segment<3>(sx::kVel) -= R_BtoW.transpose() * wind_W;
    const ForcesAndMoments with = dyn.forcesAndMoments(x, u, wind_W);
    const ForcesAndMoments without = dyn.forcesAndMoments(still, u);
    EXPECT_NEAR((with.force_B - without.force_B).norm(), 0.0, 1e-9);
    EXPECT_NEAR((with.moment_B - without.moment_B).norm(), 0.0, 1e-9);
    // The kinematics use the inertial velocity.
    const StateVector xd = dyn.derivative<double>(x, u, wind_W);
    EXPECT_NEAR((xd.segment<3>(sx::kPos) - R_BtoW * x.segment<3>(sx::kVel)).norm(), 0.0, 1e-12);
  }
}

TEST(FixedWingDynamics, KinematicAndActuatorRowsFollowEquation31) {
  const FixedWingDynamics dyn(edge540());
  core::Rng rng(11);
  const StateVector x = randomState(rng, edge540());
  const InputVector u = randomInput(rng);
  const StateVector xd = dyn.derivative<double>(x, u);
  const Eigen::Vector3d e = x.segment<3>(sx::kEuler);
  EXPECT_NEAR(
      (xd.segment<3>(sx::kEuler) - core::bodyRateToEulerRate<double>(e) * x.segment<3>(sx::kOmega)).norm(),
      0.0, 1e-12);
  EXPECT_NEAR((xd.segment<3>(sx::kDefl) - u.segment<3>(su::kSurfaceRates)).norm(), 0.0, 1e-15);
  const PropellerParams& p = dyn.params().propeller;
  EXPECT_NEAR(xd[sx::kThrust], p.a_t_per_s * x[sx::kThrust] + p.b_t_N_per_s * u[su::kThrottle], 1e-12);
  // Specific force = (all forces but gravity) / m.
  const ForcesAndMoments fm = dyn.forcesAndMoments(x, u);
  EXPECT_NEAR((dyn.specificForce_B(x, u) - (fm.force_B - fm.gravity_B) / dyn.params().mass_kg).norm(), 0.0,
              1e-12);
}

TEST(FixedWingDynamics, RigidBodyWithoutAeroConservesMomentumAndFallsWithG) {
  // A negligible plate leaves gravity only: no torque about the c.o.m. Checks the
  // omega x v, omega x J omega and Euler-rate terms of eq. 3.1 together with the integrator.
  AirframeParams a = edge540();
  FlatPlateSurface speck;
  speck.name = "speck";
  speck.area_m2 = 1e-15;
  a.surfaces = {speck};
  a.inertia_B_kg_m2 << 0.002, 0.0003, 0.0004, 0.0003, 0.003, -0.0002, 0.0004, -0.0002, 0.0045;
  a.limits.deflection_max_rad.setConstant(1.5);
  const FixedWingDynamics dyn(a);
  StateVector x = StateVector::Zero();
  x.segment<3>(sx::kEuler) = Eigen::Vector3d(0.3, -0.2, 0.5);
  x.segment<3>(sx::kVel) = Eigen::Vector3d(3.0, -1.0, 0.5);
  x.segment<3>(sx::kOmega) = Eigen::Vector3d(0.4, 1.5, -0.7);  // tumbling, away from the pitch singularity
  auto momentum_W = [&](const StateVector& s) {
    return Eigen::Vector3d(core::eulerToRotation<double>(s.segment<3>(sx::kEuler)) * a.inertia_B_kg_m2 *
                           s.segment<3>(sx::kOmega));
  };
  auto velocity_W = [&](const StateVector& s) {
    return Eigen::Vector3d(core::eulerToRotation<double>(s.segment<3>(sx::kEuler)) * s.segment<3>(sx::kVel));
  };
  auto energy = [&](const StateVector& s) {
    const Eigen::Vector3d w = s.segment<3>(sx::kOmega);
    return 0.5 * w.dot(a.inertia_B_kg_m2 * w);
  };
  const Eigen::Vector3d h0 = momentum_W(x);
  const Eigen::Vector3d v0 = velocity_W(x);
  const double e0 = energy(x);
  const double t_end = 0.8;  // pitch stays within ±90 deg for this spin
  for (int k = 0; k < 80; ++k) {
    x = rk4Step(dyn, x, InputVector::Zero(), 0.01, 4);
    ASSERT_LT(std::abs(x[sx::kEuler + 1]), 1.45) << "test spin reached the Euler singularity";
  }
  EXPECT_NEAR((momentum_W(x) - h0).norm(), 0.0, 1e-8 * h0.norm() + 1e-12);
  EXPECT_NEAR(energy(x), e0, 1e-8 * e0);
  EXPECT_NEAR((velocity_W(x) - (v0 + Eigen::Vector3d(0, 0, -kGravity_mps2 * t_end))).norm(), 0.0, 1e-8);
}

// ---- integrator ----

TEST(Integrator, ClampInputRespectsRateAndThrottleLimits) {
  const AirframeParams& a = edge540();
  const InputVector u = clampInput(a, InputVector(100.0, -100.0, 1.0, 1.7));
  EXPECT_DOUBLE_EQ(u[0], a.limits.surface_rate_max_rad_s[0]);
  EXPECT_DOUBLE_EQ(u[1], -a.limits.surface_rate_max_rad_s[1]);
  EXPECT_DOUBLE_EQ(u[2], 1.0);
  EXPECT_DOUBLE_EQ(u[3], 1.0);
  EXPECT_DOUBLE_EQ(clampInput(a, InputVector(0, 0, 0, -0.5))[3], 0.0);
}

TEST(Integrator, DeflectionStopsAtItsLimit) {
  const FixedWingDynamics dyn(edge540());
  const double lim = dyn.params().limits.deflection_max_rad[1];
  StateVector x = flowState(6.0, 0.1, 0.0);
  x[sx::kDefl + 1] = lim - 0.05;
  const InputVector u(0.0, 10.0, 0.0, 0.2);
  for (int k = 0; k < 10; ++k) x = rk4Step(dyn, x, u, 0.01, 2);
  EXPECT_DOUBLE_EQ(x[sx::kDefl + 1], lim);
  // Moving away from the stop is allowed.
  x = rk4Step(dyn, x, InputVector(0.0, -10.0, 0.0, 0.2), 0.01, 2);
  EXPECT_NEAR(x[sx::kDefl + 1], lim - 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(limitRatesAtStops(dyn.params(), x, InputVector(0, 5, 0, 0))[1], 5.0);
}

TEST(Integrator, AnglesStayWrapped) {
  const FixedWingDynamics dyn(edge540());
  StateVector x = flowState(6.0, 0.1, 0.0);
  x[sx::kEuler + 2] = kPi - 0.01;
  x[sx::kOmega + 2] = 3.0;  // yaw left through +pi
  for (int k = 0; k < 5; ++k) x = rk4Step(dyn, x, InputVector::Zero(), 0.01, 1);
  EXPECT_GT(x[sx::kEuler + 2], -kPi);
  EXPECT_LE(x[sx::kEuler + 2], kPi);
  EXPECT_LT(x[sx::kEuler + 2], 0.0);  // it crossed the cut
  // A pitch past the vertical is re-expressed with the same attitude.
  StateVector y = StateVector::Zero();
  y.segment<3>(sx::kEuler) = Eigen::Vector3d(0.3, 2.0, -0.4);
  const StateVector z = enforceStateLimits(dyn.params(), y);
  EXPECT_LE(std::abs(z[sx::kEuler + 1]), kPi / 2.0);
  EXPECT_NEAR((core::eulerToRotation<double>(z.segment<3>(sx::kEuler)) -
               core::eulerToRotation<double>(y.segment<3>(sx::kEuler)))
                  .norm(),
              0.0, 1e-12);
}

TEST(Integrator, Rk4IsFourthOrder) {
  const FixedWingDynamics dyn(edge540());
  core::Rng rng(5);
  StateVector x = randomState(rng, edge540());
  x.segment<3>(sx::kDefl).setZero();                          // clear of the deflection stops
  x.segment<3>(sx::kEuler) = Eigen::Vector3d(0.2, 0.3, 0.1);  // clear of the angle wraps
  const InputVector u(1.0, -1.0, 0.5, 0.6);
  const double dt = 0.02;
  const StateVector ref = rk4Step(dyn, x, u, dt, 256);
  const double e1 = (rk4Step(dyn, x, u, dt, 2) - ref).norm();
  const double e2 = (rk4Step(dyn, x, u, dt, 4) - ref).norm();
  EXPECT_GT(e1 / e2, 10.0);  // 16 for an exact fourth-order method
  EXPECT_LT(e1 / e2, 24.0);
}

}  // namespace
}  // namespace aerobat::model
