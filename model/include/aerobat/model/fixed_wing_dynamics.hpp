#pragma once
/// \file fixed_wing_dynamics.hpp
/// Flat-plate fixed-wing rigid-body dynamics, thesis eq. 3.1–3.2 (Basescu & Moore 2020, FR23
/// §3.1), templated on the scalar so that ceres::Jet gives exact Jacobians for the direct
/// transcription, TVLQR and the trim solver. Frames and state/input layout: DESIGN.md §3 and
/// core/vehicle_state.hpp; deflection signs: airframe.hpp.
///
///   r_dot      = R_BtoW v_B
///   euler_dot  = R_omega^-1 omega_B                  (singular at pitch = ±90 deg)
///   delta_dot  = u_cs
///   dt_dot     = a_t delta_t + b_t u_t
///   v_B_dot    = f_B / m + R_BtoW^T g - omega_B x v_B
///   omega_dot  = J^-1 (m_B - omega_B x J omega_B)
/// f_B = sum of plate normal forces + thrust [delta_t, 0, 0] + profile drag; m_B = moments of
/// the plate forces and the thrust about the centre of mass. Aerodynamic forces use the
/// air-relative velocity v_B - R_BtoW^T wind_W; the kinematics use the inertial v_B.
///
/// Thread safety: const methods only; one instance may be shared by any number of threads.
/// A ceres::Jet instantiation needs <ceres/jet.h> included before the call site.

#include <cstddef>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "aerobat/core/rotation.hpp"
#include "aerobat/core/vehicle_state.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/flat_plate_surface.hpp"

namespace aerobat::model {

/// Non-gravity forces and the moment about the centre of mass, body frame.
template <typename T>
struct BodyWrench {
  core::Vec3<T> aero_B = core::Vec3<T>::Zero();    ///< sum of plate normal forces, N
  core::Vec3<T> thrust_B = core::Vec3<T>::Zero();  ///< [delta_t, 0, 0], N
  core::Vec3<T> drag_B = core::Vec3<T>::Zero();    ///< profile drag, N
  core::Vec3<T> moment_B = core::Vec3<T>::Zero();  ///< about the c.o.m., N m
  T backwash_mps = T(0);                           ///< v_bw of eq. 3.2, m/s

  [[nodiscard]] core::Vec3<T> force_B() const { return aero_B + thrust_B + drag_B; }
};

/// Everything acting on the vehicle at one state, for tests and logging.
struct ForcesAndMoments {
  Eigen::Vector3d aero_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d thrust_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d drag_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_B = Eigen::Vector3d::Zero();  ///< m g expressed in B
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero();    ///< total, gravity included
  Eigen::Vector3d moment_B = Eigen::Vector3d::Zero();
  double backwash_mps = 0.0;
};

/// The dynamics model of one airframe (parameters copied in, inertia inverse cached).
class FixedWingDynamics {
 public:
  explicit FixedWingDynamics(AirframeParams params)
      : params_(std::move(params)),
        inertia_inv_B_(params_.inertia_B_kg_m2.inverse()),
        inv_mass_(1.0 / params_.mass_kg) {
    params_.validate();
  }

  [[nodiscard]] const AirframeParams& params() const noexcept { return params_; }

  /// State derivative x_dot = f(x, u, wind_W), thesis eq. 3.1. T = double or ceres::Jet.
  template <typename T>
  core::StateVec<T> derivative(const core::StateVec<T>& x, const core::InputVec<T>& u,
                               const core::Vec3<T>& wind_W = core::Vec3<T>::Zero()) const {
    const core::Vec3<T> euler = core::euler(x);
    const core::Vec3<T> v_B = core::velocity(x);
    const core::Vec3<T> omega_B = core::bodyRates(x);
    const core::Mat3<T> R_BtoW = core::eulerToRotation<T>(euler);
    const BodyWrench<T> w = wrenchAt(x, u, R_BtoW, wind_W);
    const core::Vec3<T> g_B =
        mixed::scale(core::Vec3<T>(R_BtoW.row(2).transpose()), -kGravity_mps2);  // R^T (0,0,-g)
    const core::Vec3<T> h_B = mixed::product(params_.inertia_B_kg_m2, omega_B);  // J omega

    core::StateVec<T> xd;
    core::position(xd) = R_BtoW * v_B;
    core::euler(xd) = core::bodyRateToEulerRate<T>(euler) * omega_B;
    core::deflections(xd) = core::surfaceRates(u);
    core::thrust(xd) = T(params_.propeller.a_t_per_s) * core::thrust(x) +
                       T(params_.propeller.b_t_N_per_s) * core::throttle(u);
    core::velocity(xd) = mixed::scale(w.force_B(), inv_mass_) + g_B - omega_B.cross(v_B);
    core::bodyRates(xd) = mixed::product(inertia_inv_B_, core::Vec3<T>(w.moment_B - omega_B.cross(h_B)));
    return xd;
  }

  /// Non-gravity forces and moments at (x, u), body frame (u matters through the surface
  /// rates, which move the control surfaces' centres of pressure).
  template <typename T>
  BodyWrench<T> wrench(const core::StateVec<T>& x, const core::InputVec<T>& u,
                       const core::Vec3<T>& wind_W = core::Vec3<T>::Zero()) const {
    return wrenchAt(x, u, core::eulerToRotation<T>(core::Vec3<T>(core::euler(x))), wind_W);
  }

  /// Every force and the moment at (x, u), double precision.
  [[nodiscard]] ForcesAndMoments forcesAndMoments(
      const core::StateVector& x, const core::InputVector& u,
      const Eigen::Vector3d& wind_W = Eigen::Vector3d::Zero()) const {
    const Eigen::Matrix3d R_BtoW = core::eulerToRotation<double>(core::euler(x));
    const BodyWrench<double> w = wrenchAt<double>(x, u, R_BtoW, wind_W);
    ForcesAndMoments f;
    f.aero_B = w.aero_B;
    f.thrust_B = w.thrust_B;
    f.drag_B = w.drag_B;
    f.gravity_B = R_BtoW.row(2).transpose() * (-kGravity_mps2 * params_.mass_kg);
    f.force_B = w.force_B() + f.gravity_B;
    f.moment_B = w.moment_B;
    f.backwash_mps = w.backwash_mps;
    return f;
  }

  /// Specific force (non-gravitational acceleration) at the c.o.m. in B, m/s^2: what an ideal
  /// accelerometer there measures.
  [[nodiscard]] Eigen::Vector3d specificForce_B(
      const core::StateVector& x, const core::InputVector& u,
      const Eigen::Vector3d& wind_W = Eigen::Vector3d::Zero()) const {
    return wrench<double>(x, u, wind_W).force_B() * inv_mass_;
  }

 private:
  template <typename T>
  BodyWrench<T> wrenchAt(const core::StateVec<T>& x, const core::InputVec<T>& u, const core::Mat3<T>& R_BtoW,
                         const core::Vec3<T>& wind_W) const {
    using std::sqrt;
    const double rho = params_.air_density_kg_m3;
    const core::Vec3<T> omega_B = core::bodyRates(x);
    const core::Vec3<T> va_B = core::velocity(x) - R_BtoW.transpose() * wind_W;
    const T delta_t = core::thrust(x);

    BodyWrench<T> w;
    // Actuator-disk backwash, eq. 3.2: v_bw = sqrt(|v_p|^2 + 2 delta_t / (rho S_disk)) - |v_p|.
    const Eigen::Vector3d& r_p = params_.propeller.r_B;
    const T vp_sq = (va_B + mixed::cross(omega_B, r_p)).squaredNorm();
    T radicand = vp_sq + delta_t * (2.0 / (rho * params_.propeller.disk_area_m2));
    if (radicand < T(0)) radicand = T(0);  // negative thrust (never reached with u_t >= 0)
    w.backwash_mps = sqrt(radicand + T(kSpeedSqEpsilon)) - sqrt(vp_sq + T(kSpeedSqEpsilon));

    for (const FlatPlateSurface& s : params_.surfaces) {
      T delta_s = T(0);
      T delta_s_dot = T(0);
      if (s.channel != DeflectionChannel::kNone) {
        const int i = static_cast<int>(s.channel);
        delta_s = T(s.deflection_sign) * core::deflections(x)[i];
        delta_s_dot = T(s.deflection_sign) * core::surfaceRates(u)[i];
      }
      const PlateWrench<T> p =
          plateWrench<T>(s, params_.air_density_kg_m3, va_B, omega_B, w.backwash_mps, delta_s, delta_s_dot);
      w.aero_B += p.force_B;
      w.moment_B += p.moment_B;
    }

    w.thrust_B = core::Vec3<T>(delta_t, T(0), T(0));
    w.moment_B += core::Vec3<T>(T(0), delta_t * r_p.z(), -(delta_t * r_p.y()));  // r_p x thrust
    if (params_.profile_drag_area_m2 > 0.0) {
      const T speed = sqrt(va_B.squaredNorm() + T(kSpeedSqEpsilon));
      w.drag_B = va_B * T(speed * (-0.5 * params_.profile_drag_area_m2 * rho));
    }
    return w;
  }

  AirframeParams params_;
  Eigen::Matrix3d inertia_inv_B_;
  double inv_mass_;
};

}  // namespace aerobat::model
