#pragma once
/// \file airframe.hpp
/// Parameters of the flat-plate fixed-wing model (thesis §3.1, eq. 3.1–3.2; FR23 §3.1), loaded
/// from `config/airframes/*.yaml` and validated on load. Body frame B: x forward, y left, z up
/// (DESIGN.md §3); positions are relative to the centre of mass.
///
/// Deflection signs (state delta = [d_a, d_e, d_r], rad), as shipped in config/airframes/:
///   d_a > 0: right aileron trailing edge down, left aileron up  -> roll left,  m_x < 0
///   d_e > 0: elevator trailing edge down                         -> nose down,  m_y > 0
///   d_r > 0: rudder trailing edge left                           -> nose left,  m_z > 0
/// (with z up, positive pitch is nose down and positive yaw is nose left). A level trim
/// therefore has negative pitch (nose up) and, for a tail-aft aircraft, negative elevator.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aerobat/core/config.hpp"
#include "aerobat/model/flat_plate_surface.hpp"

namespace aerobat::model {

inline constexpr double kGravity_mps2 = 9.81;  ///< DESIGN.md §3: gravity (0, 0, -9.81) in W

/// Propeller: thrust [delta_t, 0, 0] along +x_B at `r_B`, first-order thrust dynamics
/// d(delta_t)/dt = a_t delta_t + b_t u_t (thesis eq. 3.1), actuator-disk backwash (eq. 3.2).
struct PropellerParams {
  Eigen::Vector3d r_B = Eigen::Vector3d::Zero();  ///< m
  double disk_area_m2 = 0.0;                      ///< S_disk
  double a_t_per_s = -5.0;                        ///< a_t < 0, 1/s
  double b_t_N_per_s = 10.0;                      ///< b_t > 0, N/s per unit throttle

  /// Steady thrust at full throttle, -b_t / a_t, N.
  [[nodiscard]] double maxThrust_N() const noexcept { return -b_t_N_per_s / a_t_per_s; }
};

/// Actuator and envelope limits. Indices follow delta = [d_a, d_e, d_r].
struct AirframeLimits {
  Eigen::Vector3d deflection_max_rad = Eigen::Vector3d::Constant(0.5);  ///< |delta_i| <= this
  Eigen::Vector3d surface_rate_max_rad_s = Eigen::Vector3d::Constant(10.0);
  double throttle_min = 0.0;  ///< u_t range (thesis: [0, 1])
  double throttle_max = 1.0;
  double speed_min_mps = 4.0;  ///< airspeed range the planner may use
  double speed_max_mps = 12.0;
};

/// Everything the dynamics, the trim solver and the planners need to know about one airframe.
struct AirframeParams {
  std::string name;
  std::string source_file;  ///< where it was loaded from
  double mass_kg = 1.0;
  Eigen::Matrix3d inertia_B_kg_m2 = Eigen::Matrix3d::Identity();  ///< J about the c.o.m., tensor
  double air_density_kg_m3 = 1.225;
  std::vector<FlatPlateSurface> surfaces;
  PropellerParams propeller;
  double profile_drag_area_m2 = 0.0;  ///< C_bd of f_d = -1/2 C_bd rho |v| v (area included)
  double collision_radius_m = 0.3;    ///< sphere around the c.o.m. used by planning/collision
  AirframeLimits limits;

  /// Read and validate an `airframe` mapping. Throws core::ConfigError naming file and key.
  /// Does not reject unknown keys (the caller owns the document; see loadAirframe).
  static AirframeParams fromConfig(const core::ConfigNode& node);

  /// Check the invariants fromConfig establishes (for parameters built in code).
  /// Throws core::ConfigError naming the offending field.
  void validate() const;

  /// Multi-line human-readable summary, printed once at start.
  [[nodiscard]] std::string describe() const;
};

/// Load an airframe YAML file, validate it and reject unknown keys.
AirframeParams loadAirframe(const std::filesystem::path& path);

}  // namespace aerobat::model
