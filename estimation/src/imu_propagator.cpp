#include "aerobat/estimation/imu_propagator.hpp"

#include <Eigen/Geometry>

#include "aerobat/core/rotation.hpp"

namespace aerobat::estimation {
namespace {

const Eigen::Vector3d kGravity_W(0.0, 0.0, -ImuPropagator::kGravity);

/// One RK4 stage state: attitude quaternion (not necessarily unit inside the stages), v, p.
struct Rk4State {
  Eigen::Vector4d q;  ///< Eigen coefficient order (x, y, z, w)
  Eigen::Vector3d v;
  Eigen::Vector3d p;
};

/// Time derivative of eq. 5.3 (noise-free, biases constant) at one stage.
Rk4State derivative(const Rk4State& y, const Eigen::Vector3d& omega_B, const Eigen::Vector3d& f_B) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(y.q).normalized();
  const Eigen::Quaterniond w(0.0, omega_B.x(), omega_B.y(), omega_B.z());
  Rk4State d;
  d.q = 0.5 * (Eigen::Quaterniond(y.q) * w).coeffs();
  d.v = q.toRotationMatrix() * f_B + kGravity_W;
  d.p = y.v;
  return d;
}

Rk4State axpy(const Rk4State& y, double h, const Rk4State& k) {
  return {y.q + h * k.q, y.v + h * k.v, y.p + h * k.p};
}

/// Error-state Jacobian F of the file comment at one state.
Matrix15d errorJacobian(const ImuState& s) {
  Matrix15d F = Matrix15d::Zero();
  const Eigen::Matrix3d& R = s.R_BtoW;
  F.block<3, 3>(err::kAtt, err::kBg) = -R;
  F.block<3, 3>(err::kVel, err::kAtt) = core::skew<double>(kGravity_W);
  F.block<3, 3>(err::kVel, err::kBg) = -core::skew<double>(s.v_W) * R;
  F.block<3, 3>(err::kVel, err::kBa) = -R;
  F.block<3, 3>(err::kPos, err::kVel).setIdentity();
  F.block<3, 3>(err::kPos, err::kBg) = -core::skew<double>(s.p_W) * R;
  return F;
}

/// Noise Jacobian G for n = [n_g, n_a, n_bg, n_ba].
Eigen::Matrix<double, err::kImuDim, 12> noiseJacobian(const ImuState& s) {
  Eigen::Matrix<double, err::kImuDim, 12> G = Eigen::Matrix<double, err::kImuDim, 12>::Zero();
  const Eigen::Matrix3d& R = s.R_BtoW;
  G.block<3, 3>(err::kAtt, 0) = -R;
  G.block<3, 3>(err::kVel, 0) = -core::skew<double>(s.v_W) * R;
  G.block<3, 3>(err::kVel, 3) = -R;
  G.block<3, 3>(err::kPos, 0) = -core::skew<double>(s.p_W) * R;
  G.block<3, 3>(err::kBg, 6).setIdentity();
  G.block<3, 3>(err::kBa, 9).setIdentity();
  return G;
}

}  // namespace

ImuMeasurement interpolate(const ImuMeasurement& a, const ImuMeasurement& b, core::TimeNs t) noexcept {
  if (t <= a.t_ns || b.t_ns <= a.t_ns) return {t, a.gyro_B, a.accel_B};
  if (t >= b.t_ns) return {t, b.gyro_B, b.accel_B};
  const double s = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return {t, a.gyro_B + s * (b.gyro_B - a.gyro_B), a.accel_B + s * (b.accel_B - a.accel_B)};
}

void ImuPropagator::integrate(ImuState& imu, const ImuMeasurement& m0, const ImuMeasurement& m1) noexcept {
  const double h = core::nsToSeconds(m1.t_ns - m0.t_ns);
  imu.t_ns = m1.t_ns;
  if (h <= 0.0) return;
  const Eigen::Vector3d w0 = m0.gyro_B - imu.bg_B, w1 = m1.gyro_B - imu.bg_B;
  const Eigen::Vector3d a0 = m0.accel_B - imu.ba_B, a1 = m1.accel_B - imu.ba_B;
  const Eigen::Vector3d wm = 0.5 * (w0 + w1), am = 0.5 * (a0 + a1);

  const Rk4State y0{Eigen::Quaterniond(imu.R_BtoW).coeffs(), imu.v_W, imu.p_W};
  const Rk4State k1 = derivative(y0, w0, a0);
  const Rk4State k2 = derivative(axpy(y0, 0.5 * h, k1), wm, am);
  const Rk4State k3 = derivative(axpy(y0, 0.5 * h, k2), wm, am);
  const Rk4State k4 = derivative(axpy(y0, h, k3), w1, a1);
  const double h6 = h / 6.0;
  const Eigen::Vector4d q = y0.q + h6 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
  imu.R_BtoW = Eigen::Quaterniond(q).normalized().toRotationMatrix();
  imu.v_W = y0.v + h6 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
  imu.p_W = y0.p + h6 * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
}

void ImuPropagator::transition(const ImuState& before, const ImuState& after, double sample_dt_s, Matrix15d& Phi,
                               Matrix15d& Q) const noexcept {
  const double h = core::nsToSeconds(after.t_ns - before.t_ns);
  const Matrix15d A = (0.5 * h) * (errorJacobian(before) + errorJacobian(after));  // eq. 5.8: int F
  const Matrix15d A2 = A * A;
  Phi = Matrix15d::Identity() + A + 0.5 * A2 + (1.0 / 6.0) * A2 * A;  // exact: A^4 = 0

  Eigen::Matrix<double, 12, 1> qc;  // white-noise densities (file comment)
  const double sg2 = noise_.gyro_noise_sigma * noise_.gyro_noise_sigma * sample_dt_s;
  const double sa2 = noise_.accel_noise_sigma * noise_.accel_noise_sigma * sample_dt_s;
  qc << Eigen::Vector3d::Constant(sg2), Eigen::Vector3d::Constant(sa2),
      Eigen::Vector3d::Constant(noise_.gyro_bias_walk * noise_.gyro_bias_walk),
      Eigen::Vector3d::Constant(noise_.accel_bias_walk * noise_.accel_bias_walk);
  const Eigen::Matrix<double, err::kImuDim, 12> G0 = Phi * noiseJacobian(before);
  const Eigen::Matrix<double, err::kImuDim, 12> G1 = noiseJacobian(after);
  // eq. 5.9 by the trapezoid rule over [t_n, t_n+1].
  Q = (0.5 * h) * (G0 * qc.asDiagonal() * G0.transpose() + G1 * qc.asDiagonal() * G1.transpose());
}

void ImuPropagator::propagate(FilterState& state, const ImuMeasurement& m0, const ImuMeasurement& m1,
                              double sample_dt_s) const {
  const ImuState before = state.imu;
  integrate(state.imu, m0, m1);
  Matrix15d Phi, Q;
  transition(before, state.imu, sample_dt_s, Phi, Q);
  constexpr int kI = err::kImuDim;
  const Matrix15d P_II = state.P.topLeftCorner<kI, kI>();
  Matrix15d P_new = Phi * P_II * Phi.transpose() + Q;
  state.P.topLeftCorner<kI, kI>() = 0.5 * (P_new + P_new.transpose());
  const int nc = state.dim() - kI;
  if (nc > 0) {
    const Eigen::MatrixXd P_IC = Phi * state.P.topRightCorner(kI, nc);
    state.P.topRightCorner(kI, nc) = P_IC;
    state.P.bottomLeftCorner(nc, kI) = P_IC.transpose();
  }
}

void ImuPropagator::propagate(ImuState& imu, Matrix15d& P, const ImuMeasurement& m0, const ImuMeasurement& m1,
                              double sample_dt_s) const noexcept {
  const ImuState before = imu;
  integrate(imu, m0, m1);
  Matrix15d Phi, Q;
  transition(before, imu, sample_dt_s, Phi, Q);
  const Matrix15d P_new = Phi * P * Phi.transpose() + Q;
  P = 0.5 * (P_new + P_new.transpose());
}

}  // namespace aerobat::estimation
