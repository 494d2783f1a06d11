#pragma once
/// \file rotation.hpp
/// Rotation helpers, templated on the scalar so they work with ceres::Jet (autodiff).
/// Conventions (DESIGN.md §3): Euler angles z-y-x, euler = [phi (roll), theta (pitch),
/// psi (yaw)], R_BtoW = Rz(psi) Ry(theta) Rx(phi).

#include <cmath>

#include <Eigen/Core>

namespace aerobat::core {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

/// Below this squared angle the closed forms switch to their Taylor series.
inline constexpr double kSmallAngleSq = 1e-10;

/// [v]x such that skew(a) * b = a.cross(b).
template <typename T>
Mat3<T> skew(const Vec3<T>& v) {
  Mat3<T> m;
  m << T(0), -v.z(), v.y(), v.z(), T(0), -v.x(), -v.y(), v.x(), T(0);
  return m;
}

/// Inverse of skew: the vector of a skew-symmetric matrix.
template <typename T>
Vec3<T> vee(const Mat3<T>& m) {
  return Vec3<T>(m(2, 1), m(0, 2), m(1, 0));
}

/// R_BtoW from z-y-x Euler angles.
template <typename T>
Mat3<T> eulerToRotation(const Vec3<T>& euler) {
  using std::cos;
  using std::sin;
  const T cph = cos(euler[0]), sph = sin(euler[0]);
  const T cth = cos(euler[1]), sth = sin(euler[1]);
  const T cps = cos(euler[2]), sps = sin(euler[2]);
  Mat3<T> r;
  r << cth * cps, sph * sth * cps - cph * sps, cph * sth * cps + sph * sps,  //
      cth * sps, sph * sth * sps + cph * cps, cph * sth * sps - sph * cps,   //
      -sth, sph * cth, cph * cth;
  return r;
}

/// z-y-x Euler angles of R_BtoW; pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi].
template <typename T>
Vec3<T> rotationToEuler(const Mat3<T>& r) {
  using std::asin;
  using std::atan2;
  T s = -r(2, 0);
  if (s > T(1)) s = T(1);
  if (s < T(-1)) s = T(-1);
  return Vec3<T>(atan2(r(2, 1), r(2, 2)), asin(s), atan2(r(1, 0), r(0, 0)));
}

/// R_omega of thesis eq. 3.1: omega_B = R_omega(euler) * d(euler)/dt.
template <typename T>
Mat3<T> eulerRateToBodyRate(const Vec3<T>& euler) {
  using std::cos;
  using std::sin;
  const T cph = cos(euler[0]), sph = sin(euler[0]);
  const T cth = cos(euler[1]), sth = sin(euler[1]);
  Mat3<T> m;
  m << T(1), T(0), -sth,  //
      T(0), cph, sph * cth, T(0), -sph, cph * cth;
  return m;
}

/// R_omega^-1 of thesis eq. 3.1: d(euler)/dt = R_omega^-1 * omega_B. Singular at pitch ±pi/2.
template <typename T>
Mat3<T> bodyRateToEulerRate(const Vec3<T>& euler) {
  using std::cos;
  using std::sin;
  const T cph = cos(euler[0]), sph = sin(euler[0]);
  const T cth = cos(euler[1]), tth = sin(euler[1]) / cth;
  Mat3<T> m;
  m << T(1), sph * tth, cph * tth,  //
      T(0), cph, -sph, T(0), sph / cth, cph / cth;
  return m;
}

namespace so3 {

/// Exponential map: rotation vector phi to rotation matrix (Rodrigues).
template <typename T>
Mat3<T> exp(const Vec3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = phi.squaredNorm();
  const Mat3<T> k = skew(phi);
  if (theta_sq < T(kSmallAngleSq)) {
    return Mat3<T>::Identity() + k + T(0.5) * k * k;
  }
  const T theta = sqrt(theta_sq);
  return Mat3<T>::Identity() + (sin(theta) / theta) * k + ((T(1) - cos(theta)) / theta_sq) * k * k;
}

/// Logarithm map: rotation matrix to rotation vector with |phi| <= pi.
template <typename T>
Vec3<T> log(const Mat3<T>& r) {
  using std::acos;
  using std::sin;
  using std::sqrt;
  T c = (r.trace() - T(1)) * T(0.5);
  if (c > T(1)) c = T(1);
  if (c < T(-1)) c = T(-1);
  const Vec3<T> w = vee<T>(r - r.transpose()) * T(0.5);  // sin(theta) * axis
  if (c > T(1.0 - 1e-9)) {
    return w;  // theta ~ 0: first order
  }
  const T theta = acos(c);
  if (c < T(-0.999)) {
    // Near pi sin(theta) -> 0: the symmetric part is (1 - c) a a^T + c I.
    const Mat3<T> b = (r + r.transpose()) * T(0.5) - c * Mat3<T>::Identity();
    int col = 0;
    if (b(1, 1) > b(col, col)) col = 1;
    if (b(2, 2) > b(col, col)) col = 2;
    Vec3<T> axis = b.col(col) / sqrt(b(col, col));
    axis.normalize();
    if (axis.dot(w) < T(0)) axis = -axis;  // sign from the antisymmetric part
    return axis * theta;
  }
  return w * (theta / sin(theta));
}

/// Left Jacobian J_l(phi) of SO(3).
template <typename T>
Mat3<T> leftJacobian(const Vec3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = phi.squaredNorm();
  const Mat3<T> k = skew(phi);
  if (theta_sq < T(kSmallAngleSq)) {
    return Mat3<T>::Identity() + T(0.5) * k + (T(1) / T(6)) * k * k;
  }
  const T theta = sqrt(theta_sq);
  return Mat3<T>::Identity() + ((T(1) - cos(theta)) / theta_sq) * k +
         ((theta - sin(theta)) / (theta_sq * theta)) * k * k;
}

/// Inverse of the left Jacobian.
template <typename T>
Mat3<T> leftJacobianInverse(const Vec3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = phi.squaredNorm();
  const Mat3<T> k = skew(phi);
  if (theta_sq < T(kSmallAngleSq)) {
    return Mat3<T>::Identity() - T(0.5) * k + (T(1) / T(12)) * k * k;
  }
  const T theta = sqrt(theta_sq);
  const T coeff = T(1) / theta_sq - (T(1) + cos(theta)) / (T(2) * theta * sin(theta));
  return Mat3<T>::Identity() - T(0.5) * k + coeff * k * k;
}

/// Right Jacobian J_r(phi) = J_l(-phi): exp(phi + d) ~ exp(phi) exp(J_r(phi) d).
template <typename T>
Mat3<T> rightJacobian(const Vec3<T>& phi) {
  return leftJacobian<T>(-phi);
}

/// Inverse of the right Jacobian.
template <typename T>
Mat3<T> rightJacobianInverse(const Vec3<T>& phi) {
  return leftJacobianInverse<T>(-phi);
}

}  // namespace so3

/// An element of SE_2(3) (Barrau & Bonnabel): attitude R_BtoW, velocity v_W, position p_W.
/// The group of the UKF on Lie groups (thesis eq. 5.6).
template <typename T>
struct ExtendedPose {
  Mat3<T> R_BtoW = Mat3<T>::Identity();
  Vec3<T> v_W = Vec3<T>::Zero();
  Vec3<T> p_W = Vec3<T>::Zero();

  ExtendedPose operator*(const ExtendedPose& o) const {
    return {R_BtoW * o.R_BtoW, R_BtoW * o.v_W + v_W, R_BtoW * o.p_W + p_W};
  }
  [[nodiscard]] ExtendedPose inverse() const {
    const Mat3<T> rt = R_BtoW.transpose();
    return {rt, -rt * v_W, -rt * p_W};
  }
};

namespace se23 {

using Vec9d = Eigen::Matrix<double, 9, 1>;

/// Exponential map of SE_2(3); xi = [phi (3), nu (3), rho (3)].
template <typename T>
ExtendedPose<T> exp(const Eigen::Matrix<T, 9, 1>& xi) {
  const Vec3<T> phi = xi.template segment<3>(0);
  const Mat3<T> jl = so3::leftJacobian<T>(phi);
  return {so3::exp<T>(phi), jl * xi.template segment<3>(3), jl * xi.template segment<3>(6)};
}

/// Logarithm map of SE_2(3), the inverse of exp.
template <typename T>
Eigen::Matrix<T, 9, 1> log(const ExtendedPose<T>& x) {
  const Vec3<T> phi = so3::log<T>(x.R_BtoW);
  const Mat3<T> jl_inv = so3::leftJacobianInverse<T>(phi);
  Eigen::Matrix<T, 9, 1> xi;
  xi << phi, jl_inv * x.v_W, jl_inv * x.p_W;
  return xi;
}

}  // namespace se23

/// Wrap an angle to (-pi, pi].
inline double wrapAngle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace aerobat::core
