#include "aerobat/estimation/imu_dead_reckoning.hpp"

#include "aerobat/core/rotation.hpp"

namespace aerobat::estimation {

namespace {
const Eigen::Vector3d kGravity_W(0.0, 0.0, -9.81);
}

void writeNavState(const NavState& nav, core::StateVector& x) {
  core::position(x) = nav.p_W;
  core::euler(x) = core::rotationToEuler<double>(nav.R_BtoW);
  core::velocity(x) = nav.R_BtoW.transpose() * nav.v_W;
  core::bodyRates(x) = nav.omega_B;
}

NavState navStateFrom(const core::StateVector& x, core::TimeNs t_ns) {
  NavState nav;
  nav.t_ns = t_ns;
  nav.R_BtoW = core::eulerToRotation<double>(core::euler(x));
  nav.p_W = core::position(x);
  nav.v_W = nav.R_BtoW * core::velocity(x);
  nav.omega_B = core::bodyRates(x);
  return nav;
}

void ImuDeadReckoning::reset(const NavState& initial) {
  state_ = initial;
  initialised_ = true;
}

void ImuDeadReckoning::addImu(const core::ImuSample& sample) {
  if (!initialised_) return;
  const double dt = core::nsToSeconds(sample.header.t_sample_ns - state_.t_ns);
  if (dt <= 0.0) return;
  // Midpoint-free first-order integration on SO(3) x R^6: constant measured rates over dt.
  const Eigen::Vector3d a_W = state_.R_BtoW * sample.accel_B + kGravity_W;
  state_.p_W += state_.v_W * dt + 0.5 * a_W * dt * dt;
  state_.v_W += a_W * dt;
  state_.R_BtoW = state_.R_BtoW * core::so3::exp<double>(sample.gyro_B * dt);
  state_.omega_B = sample.gyro_B;
  state_.t_ns = sample.header.t_sample_ns;
}

}  // namespace aerobat::estimation
