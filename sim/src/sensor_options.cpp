#include "aerobat/sim/sensor_options.hpp"

#include <sstream>

#include "aerobat/core/sensor_data.hpp"

namespace aerobat::sim {
namespace {

/// A per-axis quantity: one number for all axes, or a list of three.
Eigen::Vector3d getAxes(const core::ConfigNode& cfg, const std::string& key, const Eigen::Vector3d& fallback,
                        double limit) {
  Eigen::Vector3d v = fallback;
  if (cfg.has(key) && cfg.yaml()[key].IsSequence()) {
    v = cfg.getVec3(key, fallback);
  } else if (cfg.has(key)) {
    v.setConstant(cfg.get<double>(key, 0.0));
  } else {
    (void)cfg.get<double>(key, 0.0);  // mark as read
  }
  for (int i = 0; i < 3; ++i) {
    if (!(v[i] >= -limit && v[i] <= limit)) {
      std::ostringstream os;
      os << "value " << v[i] << " is out of range (allowed: " << -limit << " to " << limit << ")";
      cfg.fail(key, os.str());
    }
  }
  return v;
}

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

}  // namespace

ImuOptions ImuOptions::fromConfig(const core::ConfigNode& cfg) {
  ImuOptions o;
  o.rate_hz = cfg.getNumber("rate_hz", o.rate_hz, 1.0, 10000.0);
  o.accel_noise_sigma = cfg.getNumber("accel_noise_sigma", o.accel_noise_sigma, 0.0, 100.0);
  o.accel_bias = getAxes(cfg, "accel_bias", o.accel_bias, 100.0);
  o.gyro_noise_sigma = cfg.getNumber("gyro_noise_sigma", o.gyro_noise_sigma, 0.0, 10.0);
  o.gyro_bias = getAxes(cfg, "gyro_bias", o.gyro_bias, 10.0);
  o.random_bias_sign = cfg.getEnum("bias_sign", "fixed", {"fixed", "random"}) == "random";
  return o;
}

std::string ImuOptions::describe() const {
  std::ostringstream os;
  os << "imu: " << rate_hz << " Hz, accel noise " << accel_noise_sigma << " m/s^2 bias " << vec(accel_bias)
     << ", gyro noise " << gyro_noise_sigma << " rad/s bias " << vec(gyro_bias) << ", bias sign "
     << (random_bias_sign ? "random" : "fixed");
  return os.str();
}

LidarOptions LidarOptions::fromConfig(const core::ConfigNode& cfg) {
  LidarOptions o;
  o.rate_hz = cfg.getNumber("rate_hz", o.rate_hz, 1.0, 10000.0);
  o.beams = static_cast<int>(cfg.getInt("beams", o.beams, 2, core::LidarScan::kMaxBeams));
  o.fov_rad = cfg.getNumber("fov_rad", o.fov_rad, 1e-3, 2.0 * std::numbers::pi);
  o.range_m = cfg.getNumber("range_m", o.range_m, 0.1, 1000.0);
  o.range_noise_sigma = cfg.getNumber("range_noise_sigma", o.range_noise_sigma, 0.0, 10.0);
  return o;
}

std::string LidarOptions::describe() const {
  std::ostringstream os;
  os << "lidar: " << rate_hz << " Hz, " << beams << " beams over " << fov_rad << " rad, range " << range_m
     << " m, range noise " << range_noise_sigma << " m";
  return os.str();
}

CameraOptions CameraOptions::fromConfig(const core::ConfigNode& cfg) {
  CameraOptions o;
  o.rate_hz = cfg.getNumber("rate_hz", o.rate_hz, 1.0, 1000.0);
  o.geometry = model::CameraGeometry::fromConfig(cfg);
  o.pixel_noise_sigma = cfg.getNumber("pixel_noise_sigma", o.pixel_noise_sigma, 0.0, 50.0);
  o.landmark_noise_sigma = cfg.getNumber("landmark_noise_sigma", o.landmark_noise_sigma, 0.0, 50.0);
  return o;
}

std::string CameraOptions::describe() const {
  std::ostringstream os;
  const model::CameraGeometry& g = geometry;
  os << "camera: " << rate_hz << " Hz, " << g.width << "x" << g.height << ", hfov " << g.hfov_rad << " rad, baseline "
     << g.baseline_m << " m, pixel noise " << pixel_noise_sigma << ", landmark noise " << landmark_noise_sigma << " px";
  return os.str();
}

}  // namespace aerobat::sim
