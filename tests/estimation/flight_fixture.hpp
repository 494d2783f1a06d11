#pragma once
/// \file flight_fixture.hpp
/// Test fixture shared by the estimation tests: a smooth kinematic flight with exact IMU
/// quantities, to drive the simulator's IMU, landmark camera and stereo renderer.
///
/// Horizontal speed V(t) and heading psi(t) are sums of smooth ramps s(tau) = tau -
/// sin(2 pi tau) / (2 pi) (zero rate at both ends), the horizontal track their integral (RK4 on
/// a 1 ms table, cubic Hermite in between), altitude a sinusoid. Attitude: yaw = heading, roll =
/// coordinated-turn bank + a sinusoidal wobble, pitch = trim + wobble, so the body rotates about
/// all axes while the gimballed cameras stay level. omega_B and the specific force follow
/// analytically from these (eq. 3.1's R_omega and f_B = R^T (a_W - g_W)).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/rotation.hpp"
#include "aerobat/core/time.hpp"
#include "aerobat/estimation/estimator.hpp"

namespace aerobat::estimation::testing {

inline constexpr double kG = 9.81;

/// A file of the source tree (AEROBAT_SOURCE_DIR is set by ctest).
inline std::filesystem::path sourcePath(const std::string& relative) {
  const char* root = std::getenv("AEROBAT_SOURCE_DIR");
  return std::filesystem::path(root != nullptr ? root : ".") / relative;
}
inline constexpr double kTwoPi = 6.283185307179586;

/// One smooth ramp of `delta` over [t0, t0 + duration].
struct Ramp {
  double t0 = 0.0;
  double duration = 1.0;
  double delta = 0.0;
};

/// Truth at one instant.
struct FlightSample {
  double t = 0.0;
  Eigen::Matrix3d R_BtoW = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();
  double yaw = 0.0;  ///< heading, what the gimbal follows
};

struct FlightProfile {
  Eigen::Vector3d p0_W = Eigen::Vector3d(8.0, 9.6, 1.5);
  double yaw0 = 0.0;
  double speed0 = 6.0;
  std::vector<Ramp> speed_ramps;    ///< m/s
  std::vector<Ramp> heading_ramps;  ///< rad
  double z_amplitude = 0.15, z_freq_hz = 0.3;
  double roll_amplitude = 0.15, roll_freq_hz = 0.5;
  double pitch0 = -0.08, pitch_amplitude = 0.08, pitch_freq_hz = 0.4;
  double duration = 10.0;
};

class KinematicFlight {
 public:
  explicit KinematicFlight(FlightProfile profile) : f_(std::move(profile)) {
    const int n = static_cast<int>(std::ceil(f_.duration / kTableDt)) + 2;
    xy_.reserve(static_cast<std::size_t>(n));
    Eigen::Vector2d p = f_.p0_W.head<2>();
    xy_.push_back(p);
    for (int i = 1; i < n; ++i) {  // RK4 on p_dot = V (cos psi, sin psi)
      const double t = (i - 1) * kTableDt;
      const Eigen::Vector2d k1 = vxy(t), k2 = vxy(t + 0.5 * kTableDt), k4 = vxy(t + kTableDt);
      p += kTableDt / 6.0 * (k1 + 4.0 * k2 + k4);
      xy_.push_back(p);
    }
  }

  [[nodiscard]] double duration() const noexcept { return f_.duration; }

  [[nodiscard]] FlightSample at(double t) const {
    FlightSample s;
    s.t = t;
    double V, Vd, psi, psid, psidd;
    speed(t, V, Vd);
    heading(t, psi, psid, psidd);
    const double wz = kTwoPi * f_.z_freq_hz;
    const double z = f_.p0_W.z() + f_.z_amplitude * std::sin(wz * t);
    const double zd = f_.z_amplitude * wz * std::cos(wz * t);
    const double zdd = -f_.z_amplitude * wz * wz * std::sin(wz * t);
    // Horizontal position: cubic Hermite on the RK4 table.
    const double u = std::clamp(t / kTableDt, 0.0, static_cast<double>(xy_.size() - 2));
    const auto i = static_cast<std::size_t>(u);
    const double a = u - static_cast<double>(i), t0 = static_cast<double>(i) * kTableDt;
    const Eigen::Vector2d p0 = xy_[i], p1 = xy_[i + 1], m0 = vxy(t0) * kTableDt, m1 = vxy(t0 + kTableDt) * kTableDt;
    const double a2 = a * a, a3 = a2 * a;
    const Eigen::Vector2d pxy = (2 * a3 - 3 * a2 + 1) * p0 + (a3 - 2 * a2 + a) * m0 + (-2 * a3 + 3 * a2) * p1 +
                                (a3 - a2) * m1;
    s.p_W << pxy, z;
    const Eigen::Vector2d dir(std::cos(psi), std::sin(psi)), nrm(-std::sin(psi), std::cos(psi));
    s.v_W << V * dir, zd;
    s.a_W << Vd * dir + V * psid * nrm, zdd;

    // Attitude: z-y-x Euler [roll, pitch, yaw] and its rate.
    const double wr = kTwoPi * f_.roll_freq_hz, wp = kTwoPi * f_.pitch_freq_hz;
    const double q = V * psid / kG;
    const double roll = std::atan(q) + f_.roll_amplitude * std::sin(wr * t);
    const double roll_d = (Vd * psid + V * psidd) / kG / (1.0 + q * q) + f_.roll_amplitude * wr * std::cos(wr * t);
    const double pitch = f_.pitch0 + f_.pitch_amplitude * std::sin(wp * t);
    const double pitch_d = f_.pitch_amplitude * wp * std::cos(wp * t);
    const Eigen::Vector3d euler(roll, pitch, psi), euler_d(roll_d, pitch_d, psid);
    s.R_BtoW = core::eulerToRotation<double>(euler);
    s.omega_B = core::eulerRateToBodyRate<double>(euler) * euler_d;
    s.specific_force_B = s.R_BtoW.transpose() * (s.a_W + Eigen::Vector3d(0.0, 0.0, kG));
    s.yaw = core::rotationToEuler<double>(s.R_BtoW).z();
    return s;
  }

 private:
  static constexpr double kTableDt = 1e-3;

  static double rampValue(double tau) { return tau - std::sin(kTwoPi * tau) / kTwoPi; }

  void sum(const std::vector<Ramp>& ramps, double t, double& v, double& d, double& dd) const {
    for (const Ramp& r : ramps) {
      const double tau = (t - r.t0) / r.duration;
      if (tau <= 0.0) continue;
      if (tau >= 1.0) {
        v += r.delta;
        continue;
      }
      v += r.delta * rampValue(tau);
      d += r.delta * (1.0 - std::cos(kTwoPi * tau)) / r.duration;
      dd += r.delta * kTwoPi * std::sin(kTwoPi * tau) / (r.duration * r.duration);
    }
  }
  void speed(double t, double& V, double& Vd) const {
    double dd = 0.0;
    V = f_.speed0;
    Vd = 0.0;
    sum(f_.speed_ramps, t, V, Vd, dd);
  }
  void heading(double t, double& psi, double& psid, double& psidd) const {
    psi = f_.yaw0;
    psid = 0.0;
    psidd = 0.0;
    sum(f_.heading_ramps, t, psi, psid, psidd);
  }
  [[nodiscard]] Eigen::Vector2d vxy(double t) const {
    double V, Vd, psi, psid, psidd;
    speed(t, V, Vd);
    heading(t, psi, psid, psidd);
    return V * Eigen::Vector2d(std::cos(psi), std::sin(psi));
  }

  FlightProfile f_;
  std::vector<Eigen::Vector2d> xy_;
};

/// The hallway's first (left) corner: 9 s from (5, 9.6) east along corridor A at 6 m/s,
/// slowing to 3 m/s through the 90 degree turn (peak yaw rate 2.2 rad/s), then north along
/// corridor B back at 6 m/s to (31.9, 28.6). At least 1.2 m from every wall.
inline FlightProfile hallwayCornerProfile() {
  FlightProfile p;
  p.p0_W = Eigen::Vector3d(5.0, 9.6, 1.5);
  p.speed0 = 6.0;
  p.speed_ramps = {{2.9, 1.2, -3.0}, {5.75, 1.4, 3.0}};
  p.heading_ramps = {{4.65, 1.4, 1.5707963267948966}};
  p.duration = 9.0;
  return p;
}

/// Truth as a NavState (zero covariance).
inline NavState truthNav(const FlightSample& s, core::TimeNs t_ns) {
  NavState n;
  n.t_ns = t_ns;
  n.R_BtoW = s.R_BtoW;
  n.v_W = s.v_W;
  n.p_W = s.p_W;
  n.omega_B = s.omega_B;
  return n;
}

/// World-frame attitude error dtheta with R_true = exp(dtheta) R_est (NavState convention).
inline Eigen::Vector3d attitudeError(const Eigen::Matrix3d& R_true, const Eigen::Matrix3d& R_est) {
  return core::so3::log<double>(Eigen::Matrix3d(R_true * R_est.transpose()));
}

}  // namespace aerobat::estimation::testing
