#pragma once
/// \file flat_plate_surface.hpp
/// One flat-plate aerodynamic surface of the component model of thesis §3.1 (Basescu & Moore
/// 2020, FR23 §3.1): the plate makes only a normal force f = 1/2 C_n rho |v_s|^2 S with the
/// flat-plate coefficient C_n = 2 sin(alpha_s) (Hoerner & Borst 1985).
///
/// Geometry, all in the body frame B (x forward, y left, z up), origin at the centre of mass:
///   n0        unit plate normal with the surface undeflected,
///   c0        unit chord direction pointing forward (body x projected onto the plate),
///   r_h       hinge point (for a fixed plate: its centre of pressure),
///   l_s       hinge-to-centre-of-pressure length, measured aft along the chord (0 = fixed).
/// A deflection delta_s > 0 turns the plate about its hinge line (n0 x c0) so that the trailing
/// edge moves towards -n0: for a horizontal plate with n0 = +z that is "trailing edge down".
///   n(delta) = cos(delta) n0 - sin(delta) c0
///   a(delta) = -cos(delta) c0 - sin(delta) n0        (aft chord direction, hinge -> c.p.)
///   r_cp     = r_h + l_s a(delta)
/// The surface velocity of thesis eq. 3.2, v_s = R_s (v + w x r_h + gamma v_bw) +
/// (R_s w + w_s) x r_s, is evaluated here in body axes (R_s is a rotation, so only the frame of
/// the numbers changes): v_cp = v_air + w x r_cp + gamma v_bw e_x - l_s delta_dot n(delta).

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aerobat/core/rotation.hpp"

namespace aerobat::model {

/// Which state deflection drives a surface (index into delta = [d_a, d_e, d_r]).
enum class DeflectionChannel : int { kNone = -1, kAileron = 0, kElevator = 1, kRudder = 2 };

/// Regularisation inside square roots, m^2/s^2: keeps |v| and its derivative finite for
/// ceres::Jet at zero airspeed (d sqrt(x)/dx is infinite at 0). Changes speeds by < 1e-6 m/s.
inline constexpr double kSpeedSqEpsilon = 1e-12;

/// Parameters of one flat plate (see the file comment for the frames).
struct FlatPlateSurface {
  std::string name;
  double area_m2 = 0.0;                                  ///< effective area (identified scale applied)
  Eigen::Vector3d normal_B = Eigen::Vector3d::UnitZ();   ///< n0, unit
  Eigen::Vector3d chord_B = Eigen::Vector3d::UnitX();    ///< c0, unit, forward, orthogonal to n0
  Eigen::Vector3d r_hinge_B = Eigen::Vector3d::Zero();   ///< r_h, m
  double hinge_to_cp_m = 0.0;                            ///< l_s, m
  DeflectionChannel channel = DeflectionChannel::kNone;  ///< which deflection drives it
  double deflection_sign = 1.0;                          ///< delta_s = sign * delta[channel]
  double backwash_gain = 0.0;                            ///< gamma_i of eq. 3.2 (0: outside the wash)
};

/// Force and moment (about the centre of mass) of one plate, body frame.
template <typename T>
struct PlateWrench {
  core::Vec3<T> force_B;
  core::Vec3<T> moment_B;
};

/// Mixed scalar/constant vector products. With T = ceres::Jet a Jet times a double costs about
/// half a Jet times a Jet, so the airframe's constants stay double instead of being cast.
namespace mixed {
template <typename T>
core::Vec3<T> scale(const T& k, const Eigen::Vector3d& b) {
  return core::Vec3<T>(k * b.x(), k * b.y(), k * b.z());
}
template <typename T>
core::Vec3<T> scale(const core::Vec3<T>& a, double k) {
  return core::Vec3<T>(a.x() * k, a.y() * k, a.z() * k);
}
template <typename T>
T dot(const core::Vec3<T>& a, const Eigen::Vector3d& b) {
  return a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}
/// a x b
template <typename T>
core::Vec3<T> cross(const core::Vec3<T>& a, const Eigen::Vector3d& b) {
  return core::Vec3<T>(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
                       a.x() * b.y() - a.y() * b.x());
}
/// a x b with the constant on the left (a separate name: for T = double the overloads coincide).
template <typename T>
core::Vec3<T> crossLeft(const Eigen::Vector3d& a, const core::Vec3<T>& b) {
  return core::Vec3<T>(b.z() * a.y() - b.y() * a.z(), b.x() * a.z() - b.z() * a.x(),
                       b.y() * a.x() - b.x() * a.y());
}
/// m b
template <typename T>
core::Vec3<T> product(const Eigen::Matrix3d& m, const core::Vec3<T>& b) {
  return core::Vec3<T>(b.x() * m(0, 0) + b.y() * m(0, 1) + b.z() * m(0, 2),
                       b.x() * m(1, 0) + b.y() * m(1, 1) + b.z() * m(1, 2),
                       b.x() * m(2, 0) + b.y() * m(2, 1) + b.z() * m(2, 2));
}
}  // namespace mixed

/// Normal force of one plate and its moment about the centre of mass (thesis eq. 3.2).
/// `va_B` is the air-relative velocity of the centre of mass, `v_bw` the propeller backwash
/// speed (along +x_B), `delta_s` / `delta_s_dot` the plate's own deflection and rate
/// (already multiplied by its sign; ignored for a fixed plate). Smooth in all arguments,
/// including alpha_s = 90 deg and beyond: f_n = -rho S |v_cp| (v_cp . n) equals
/// 1/2 (2 sin alpha) rho |v|^2 S without any atan.
template <typename T>
PlateWrench<T> plateWrench(const FlatPlateSurface& s, double rho, const core::Vec3<T>& va_B,
                           const core::Vec3<T>& omega_B, const T& v_bw, const T& delta_s,
                           const T& delta_s_dot) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double rho_s = -rho * s.area_m2;
  PlateWrench<T> w;
  if (s.channel == DeflectionChannel::kNone) {
    // Fixed plate: centre of pressure at r_h, constant normal.
    core::Vec3<T> v_cp = va_B + mixed::cross(omega_B, s.r_hinge_B);
    v_cp.x() += v_bw * s.backwash_gain;
    const T speed = sqrt(v_cp.squaredNorm() + T(kSpeedSqEpsilon));
    w.force_B = mixed::scale(T(speed * mixed::dot(v_cp, s.normal_B) * rho_s), s.normal_B);
    w.moment_B = mixed::crossLeft(s.r_hinge_B, w.force_B);
    return w;
  }
  const T cd = cos(delta_s);
  const T sd = sin(delta_s);
  const core::Vec3<T> n = mixed::scale(cd, s.normal_B) - mixed::scale(sd, s.chord_B);
  const core::Vec3<T> aft = -(mixed::scale(cd, s.chord_B) + mixed::scale(sd, s.normal_B));
  const core::Vec3<T> arm = mixed::scale(aft, s.hinge_to_cp_m);  // hinge -> c.p.
  const core::Vec3<T> r_cp = arm + s.r_hinge_B.cast<T>();
  // The c.p. swings about the hinge at l_s delta_dot along -n (trailing edge towards -n).
  core::Vec3<T> v_cp = va_B + omega_B.cross(r_cp) - n * T(delta_s_dot * s.hinge_to_cp_m);
  v_cp.x() += v_bw * s.backwash_gain;
  const T speed = sqrt(v_cp.squaredNorm() + T(kSpeedSqEpsilon));
  const T f_n = speed * v_cp.dot(n) * rho_s;
  w.force_B = n * f_n;
  w.moment_B = r_cp.cross(w.force_B);
  return w;
}

}  // namespace aerobat::model
