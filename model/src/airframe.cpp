#include "aerobat/model/airframe.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace aerobat::model {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A number that must be present and within [lo, hi].
double requireNumber(const core::ConfigNode& node, const std::string& key, double lo, double hi) {
  if (!node.has(key)) node.fail(key, "missing required key");
  return node.getNumber(key, kNaN, lo, hi);
}

Eigen::Vector3d requireVec3(const core::ConfigNode& node, const std::string& key) {
  if (!node.has(key)) node.fail(key, "missing required key");
  const Eigen::Vector3d v = node.getVec3(key, Eigen::Vector3d::Zero());
  if (!v.allFinite()) node.fail(key, "values must be finite");
  return v;
}

/// Three per-channel numbers [aileron, elevator, rudder], each within [lo, hi].
Eigen::Vector3d channelTriple(const core::ConfigNode& node, const std::string& key, double lo, double hi) {
  const Eigen::Vector3d v = requireVec3(node, key);
  for (int i = 0; i < 3; ++i) {
    if (!(v[i] >= lo && v[i] <= hi)) {
      std::ostringstream os;
      os << "entry " << i << " ("
         << (i == 0   ? "aileron"
             : i == 1 ? "elevator"
                      : "rudder")
         << ") = " << v[i] << " is out of range (allowed: " << lo << " to " << hi << ")";
      node.fail(key, os.str());
    }
  }
  return v;
}

Eigen::Matrix3d readInertia(const core::ConfigNode& parent) {
  if (!parent.has("inertia_kg_m2")) parent.fail("inertia_kg_m2", "missing required key");
  const core::ConfigNode n = parent.child("inertia_kg_m2");
  Eigen::Matrix3d j;
  j(0, 0) = requireNumber(n, "ixx", 1e-9, 1e6);
  j(1, 1) = requireNumber(n, "iyy", 1e-9, 1e6);
  j(2, 2) = requireNumber(n, "izz", 1e-9, 1e6);
  j(0, 1) = j(1, 0) = n.getNumber("ixy", 0.0, -1e6, 1e6);
  j(0, 2) = j(2, 0) = n.getNumber("ixz", 0.0, -1e6, 1e6);
  j(1, 2) = j(2, 1) = n.getNumber("iyz", 0.0, -1e6, 1e6);
  // Eigenvalues in increasing order: the principal moments.
  const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(j).eigenvalues();
  if (!(p[0] > 0.0)) parent.fail("inertia_kg_m2", "the inertia tensor is not positive definite");
  // Principal moments of a real body obey the triangle inequality.
  if (p[0] + p[1] < p[2] * (1.0 - 1e-9)) {
    parent.fail("inertia_kg_m2", "principal moments violate I1 + I2 >= I3 (no real body has them)");
  }
  return j;
}

FlatPlateSurface readSurface(const core::ConfigNode& n, const std::string& name) {
  FlatPlateSurface s;
  s.name = name;
  s.area_m2 = requireNumber(n, "area_m2", 1e-9, 100.0) * n.getNumber("area_scale", 1.0, 1e-3, 100.0);
  const Eigen::Vector3d normal = requireVec3(n, "normal");
  if (normal.norm() < 1e-9) n.fail("normal", "must be a non-zero vector");
  s.normal_B = normal.normalized();
  s.r_hinge_B = requireVec3(n, "position_m");
  const std::string channel = n.getEnum("deflection", "none", {"none", "aileron", "elevator", "rudder"});
  s.channel = channel == "aileron"    ? DeflectionChannel::kAileron
              : channel == "elevator" ? DeflectionChannel::kElevator
              : channel == "rudder"   ? DeflectionChannel::kRudder
                                      : DeflectionChannel::kNone;
  s.deflection_sign = n.getNumber("sign", 1.0, -1.0, 1.0);
  if (s.deflection_sign != 1.0 && s.deflection_sign != -1.0) n.fail("sign", "must be 1 or -1");
  s.hinge_to_cp_m = n.getNumber("hinge_to_cp_m", 0.0, 0.0, 10.0);
  if (s.channel == DeflectionChannel::kNone && s.hinge_to_cp_m != 0.0) {
    n.fail("hinge_to_cp_m",
           "must be 0 for a fixed plate (deflection: none); position_m is its centre of pressure");
  }
  s.backwash_gain = n.getNumber("backwash", 0.0, 0.0, 5.0);
  // Chord: body x projected onto the plate (z for a plate facing forward).
  Eigen::Vector3d c = Eigen::Vector3d::UnitX() - s.normal_B.x() * s.normal_B;
  if (c.norm() < 0.2) {
    if (s.channel != DeflectionChannel::kNone) {
      n.fail("normal",
             "a control surface's normal must not point along body x (its hinge line is undefined)");
    }
    c = Eigen::Vector3d::UnitZ() - s.normal_B.z() * s.normal_B;
  }
  s.chord_B = c.normalized();
  return s;
}

std::vector<FlatPlateSurface> readSurfaces(const core::ConfigNode& parent) {
  if (!parent.has("surfaces")) parent.fail("surfaces", "missing required key");
  const core::ConfigNode n = parent.child("surfaces");
  std::vector<FlatPlateSurface> out;
  for (const auto& kv : n.yaml()) {
    const std::string name = n.keyName(kv.first);
    out.push_back(readSurface(n.child(name), name));
  }
  if (out.empty()) parent.fail("surfaces", "at least one surface is required");
  return out;
}

PropellerParams readPropeller(const core::ConfigNode& parent) {
  if (!parent.has("propeller")) parent.fail("propeller", "missing required key");
  const core::ConfigNode n = parent.child("propeller");
  PropellerParams p;
  p.r_B = requireVec3(n, "position_m");
  p.disk_area_m2 = requireNumber(n, "disk_area_m2", 1e-6, 100.0);
  p.a_t_per_s = requireNumber(n, "a_t", -1e4, -1e-6);
  p.b_t_N_per_s = requireNumber(n, "b_t", 1e-6, 1e6);
  return p;
}

AirframeLimits readLimits(const core::ConfigNode& parent) {
  if (!parent.has("limits")) parent.fail("limits", "missing required key");
  const core::ConfigNode n = parent.child("limits");
  AirframeLimits l;
  l.deflection_max_rad = channelTriple(n, "deflection_max_rad", 1e-3, kPi / 2.0);
  l.surface_rate_max_rad_s = channelTriple(n, "surface_rate_max_rad_s", 1e-3, 1000.0);
  if (!n.has("speed_range_mps")) n.fail("speed_range_mps", "missing required key");
  const auto speed = n.getNumbers("speed_range_mps", {}, 2);
  if (!(speed[0] > 0.0 && speed[1] > speed[0] && speed[1] <= 200.0)) {
    n.fail("speed_range_mps", "expected [min, max] with 0 < min < max <= 200");
  }
  l.speed_min_mps = speed[0];
  l.speed_max_mps = speed[1];
  return l;
}

std::string channelName(DeflectionChannel c) {
  switch (c) {
    case DeflectionChannel::kAileron:
      return "aileron";
    case DeflectionChannel::kElevator:
      return "elevator";
    case DeflectionChannel::kRudder:
      return "rudder";
    case DeflectionChannel::kNone:
      break;
  }
  return "fixed";
}

}  // namespace

AirframeParams AirframeParams::fromConfig(const core::ConfigNode& node) {
  AirframeParams a;
  a.source_file = node.file();
  a.name = node.get<std::string>("name", std::filesystem::path(node.file()).stem().string());
  a.mass_kg = requireNumber(node, "mass_kg", 1e-6, 1e4);
  a.inertia_B_kg_m2 = readInertia(node);
  a.air_density_kg_m3 = node.getNumber("air_density_kg_m3", 1.225, 0.01, 5.0);
  a.collision_radius_m = requireNumber(node, "collision_radius_m", 1e-3, 100.0);
  a.profile_drag_area_m2 = node.getNumber("profile_drag_area_m2", 0.0, 0.0, 100.0);
  a.propeller = readPropeller(node);
  a.limits = readLimits(node);
  a.surfaces = readSurfaces(node);
  a.validate();
  return a;
}

void AirframeParams::validate() const {
  const std::string where = "airframe '" + name + "'" + (source_file.empty() ? "" : " (" + source_file + ")");
  auto bad = [&](const std::string& what) { throw core::ConfigError(where + ": " + what); };
  if (!(mass_kg > 0.0)) bad("mass_kg must be > 0");
  if (!inertia_B_kg_m2.allFinite() || !inertia_B_kg_m2.isApprox(inertia_B_kg_m2.transpose()) ||
      !(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia_B_kg_m2).eigenvalues().minCoeff() > 0.0)) {
    bad("inertia_kg_m2 must be symmetric positive definite");
  }
  if (!(air_density_kg_m3 > 0.0)) bad("air_density_kg_m3 must be > 0");
  if (!(propeller.disk_area_m2 > 0.0)) bad("propeller.disk_area_m2 must be > 0");
  if (!(propeller.a_t_per_s < 0.0)) bad("propeller.a_t must be < 0 (stable thrust dynamics)");
  if (!(propeller.b_t_N_per_s > 0.0)) bad("propeller.b_t must be > 0");
  if (!(collision_radius_m > 0.0)) bad("collision_radius_m must be > 0");
  if (!(profile_drag_area_m2 >= 0.0)) bad("profile_drag_area_m2 must be >= 0");
  if (!(limits.deflection_max_rad.minCoeff() > 0.0) || !(limits.surface_rate_max_rad_s.minCoeff() > 0.0)) {
    bad("limits must be > 0");
  }
  if (!(limits.throttle_min >= 0.0 && limits.throttle_max <= 1.0 &&
        limits.throttle_min < limits.throttle_max)) {
    bad("throttle limits must satisfy 0 <= min < max <= 1");
  }
  if (!(limits.speed_min_mps > 0.0 && limits.speed_max_mps > limits.speed_min_mps)) bad("bad speed range");
  if (surfaces.empty()) bad("at least one surface is required");
  for (const auto& s : surfaces) {
    const std::string sw = "surfaces." + s.name + ": ";
    if (!(s.area_m2 > 0.0)) bad(sw + "area must be > 0");
    if (std::abs(s.normal_B.norm() - 1.0) > 1e-9 || std::abs(s.chord_B.norm() - 1.0) > 1e-9 ||
        std::abs(s.normal_B.dot(s.chord_B)) > 1e-9) {
      bad(sw + "normal and chord must be orthonormal");
    }
    if (!s.r_hinge_B.allFinite()) bad(sw + "position must be finite");
    if (!(s.hinge_to_cp_m >= 0.0)) bad(sw + "hinge_to_cp_m must be >= 0");
    if (!(s.backwash_gain >= 0.0)) bad(sw + "backwash must be >= 0");
    if (s.deflection_sign != 1.0 && s.deflection_sign != -1.0) bad(sw + "sign must be 1 or -1");
  }
}

std::string AirframeParams::describe() const {
  std::ostringstream os;
  os << std::setprecision(4);
  const Eigen::Matrix3d& j = inertia_B_kg_m2;
  os << "airframe " << name << " (" << source_file << ")\n"
     << "  mass " << mass_kg << " kg, inertia [kg m^2] Ixx " << j(0, 0) << " Iyy " << j(1, 1) << " Izz "
     << j(2, 2) << " Ixy " << j(0, 1) << " Ixz " << j(0, 2) << " Iyz " << j(1, 2) << "\n"
     << "  rho " << air_density_kg_m3 << " kg/m^3, profile drag area " << profile_drag_area_m2
     << " m^2, collision radius " << collision_radius_m << " m\n"
     << "  propeller at [" << propeller.r_B.transpose() << "] m, S_disk " << propeller.disk_area_m2
     << " m^2, a_t " << propeller.a_t_per_s << " 1/s, b_t " << propeller.b_t_N_per_s << " N/s, max thrust "
     << propeller.maxThrust_N() << " N (T/W " << propeller.maxThrust_N() / (mass_kg * kGravity_mps2) << ")\n"
     << "  limits: deflection [a e r] " << limits.deflection_max_rad.transpose() << " rad, rate "
     << limits.surface_rate_max_rad_s.transpose() << " rad/s, throttle [" << limits.throttle_min << ", "
     << limits.throttle_max << "], speed [" << limits.speed_min_mps << ", " << limits.speed_max_mps
     << "] m/s\n"
     << "  " << surfaces.size() << " surfaces:\n";
  for (const auto& s : surfaces) {
    os << "    " << std::left << std::setw(20) << s.name << std::right << " S " << std::setw(8) << s.area_m2
       << " m^2  n [" << s.normal_B.transpose() << "]  r_h [" << s.r_hinge_B.transpose() << "] m";
    if (s.channel != DeflectionChannel::kNone) {
      os << "  " << (s.deflection_sign > 0 ? "+" : "-") << channelName(s.channel) << " l_s "
         << s.hinge_to_cp_m;
    }
    if (s.backwash_gain > 0.0) os << "  gamma " << s.backwash_gain;
    os << "\n";
  }
  return os.str();
}

AirframeParams loadAirframe(const std::filesystem::path& path) {
  const core::ConfigNode root = core::ConfigNode::loadFile(path);
  AirframeParams a = AirframeParams::fromConfig(root);
  root.rejectUnknownKeys();
  return a;
}

}  // namespace aerobat::model
