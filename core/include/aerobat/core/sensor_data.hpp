#pragma once
/// \file sensor_data.hpp
/// Sensor messages. Each carries t_sample_ns (time of the data), t_publish_ns (monotonic
/// time it was handed on) and seq, so latency and drops can be computed (DESIGN.md §3).
/// ImuSample and LidarScan are fixed-size and never allocate when copied (Eigen members make them not
/// formally trivially copyable), so they travel through SpscQueue by value without allocating;
/// a StereoFrame is large and travels as std::shared_ptr<const StereoFrame>.
/// They carry what a real sensor gives, never the true sensor pose: ground truth travels only
/// in the simulator's truth samples (STYLE.md rule 12), and consumers take the pose from the
/// estimate.

#include <array>
#include <cstdint>
#include <type_traits>

#include <Eigen/Core>

#include "aerobat/core/image.hpp"
#include "aerobat/core/time.hpp"

namespace aerobat::core {

/// Common header of every message between tasks.
struct MsgHeader {
  TimeNs t_sample_ns = 0;
  TimeNs t_publish_ns = 0;
  std::uint64_t seq = 0;
};

/// IMU sample in the body frame: specific force (m/s^2) and angular rate (rad/s).
struct ImuSample {
  MsgHeader header;
  Eigen::Vector3d accel_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();
};

/// Planar LIDAR scan from a roll/pitch-gimballed sensor (horizontal scan plane).
struct LidarScan {
  static constexpr int kMaxBeams = 256;
  MsgHeader header;
  double angle_min = 0.0;                 ///< first beam, rad, relative to the sensor's heading
  double angle_increment = 0.0;           ///< rad
  double range_max = 0.0;                 ///< m; a beam at range_max hit nothing
  int beam_count = 0;
  std::array<float, kMaxBeams> ranges{};  ///< m
};

/// Rectified stereo pair from a roll/pitch-gimballed camera with a horizontal baseline.
struct StereoFrame {
  MsgHeader header;
  ImageU8 left;
  ImageU8 right;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  ///< pinhole intrinsics, pixels
  double baseline_m = 0.0;
};

static_assert(std::is_trivially_copyable_v<MsgHeader>);
// Fixed-size: copying never allocates (what the queues rely on).
static_assert(std::is_trivially_destructible_v<ImuSample>);
static_assert(std::is_trivially_destructible_v<LidarScan>);

}  // namespace aerobat::core
