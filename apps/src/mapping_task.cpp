#include "aerobat/apps/mapping_task.hpp"

#include <chrono>
#include <cmath>

#include <opencv2/core.hpp>

#include "aerobat/core/rotation.hpp"
#include "aerobat/model/camera_rig.hpp"

namespace aerobat::apps {

MapPtr knownMapSnapshot(const sim::World& world) {
  auto grid = mapping::OccupancyGrid2D::fromOccupancy(world.width(), world.height(), world.resolution(),
                                                      world.origin(), world.occupancy());
  return mapping::MapSnapshot::build(std::move(grid), mapping::UnknownPolicy::kOccupied, 0, 1);
}

EstimatedSensorPose extrapolatePose(const EstimateMsg& estimate, core::TimeNs t_sample_ns) {
  const core::StateVector& x = estimate.x;
  const double dt = core::nsToSeconds(t_sample_ns - estimate.header.t_sample_ns);
  const Eigen::Vector3d euler = x.segment<3>(core::sx::kEuler);
  const Eigen::Vector3d v_B = x.segment<3>(core::sx::kVel);
  const Eigen::Vector3d omega_B = x.segment<3>(core::sx::kOmega);
  const Eigen::Matrix3d R_BtoW = core::eulerToRotation<double>(euler);
  // z-y-x Euler kinematics: yaw rate = (q sin(phi) + r cos(phi)) / cos(theta).
  const double c_theta = std::max(std::abs(std::cos(euler[1])), 1e-3);
  const double yaw_rate = (omega_B[1] * std::sin(euler[0]) + omega_B[2] * std::cos(euler[0])) / c_theta;
  EstimatedSensorPose pose;
  pose.p_BinW = x.segment<3>(core::sx::kPos) + dt * (R_BtoW * v_B);
  pose.yaw = euler[2] + dt * yaw_rate;
  return pose;
}

MappingTask::MappingTask(const Mission& mission, Channels& channels)
    : middleware::Task(mission.task("mapping")), mission_(mission), ch_(channels) {
  observed_ = mission.map == "observed";
  if (!observed_) {
    snapshot_ = knownMapSnapshot(*mission.world);
    return;
  }
  stereo_ = mission.sensor == "stereo";
  mapper_ = std::make_shared<mapping::OctomapMapper>(mission.mapping.octomap);
  if (stereo_) {
    stereo_recon_ = std::make_unique<mapping::StereoReconstruction>(mission.mapping.stereo);
    cv::setNumThreads(0);  // sequential on the task's own thread: see the file comment
  }
  const sim::World& w = *mission.world;
  const double res = mission.mapping.octomap.resolution_m;
  const Eigen::Vector2d extent = w.boundsMax() - w.boundsMin();
  geometry_.width = static_cast<int>(std::ceil(extent.x() / res - 1e-9));
  geometry_.height = static_cast<int>(std::ceil(extent.y() / res - 1e-9));
  geometry_.origin_W = w.boundsMin();
  update_ms_.reserve(static_cast<std::size_t>((mission.time_limit_s + 2.0) * config().rateHz()) + 16);
}

void MappingTask::step(core::TimeNs t_release_ns) {
  if (observed_) stepObserved(t_release_ns);
  // Known map: nothing to integrate; the sensor queues stay empty (the sim does not fill them).
}

void MappingTask::stepObserved(core::TimeNs t_release_ns) {
  (void)t_release_ns;
  const auto t0 = std::chrono::steady_clock::now();
  const auto est = ch_.estimate_to_mapping.read();
  const bool have_pose = est.generation > 0 && est.value.valid;
  int inserted = 0;
  core::TimeNs t_newest_ns = 0;
  while (const core::LidarScan* s = ch_.lidar.front()) {
    if (have_pose) {
      scan_ = *s;
      const EstimatedSensorPose pose = extrapolatePose(est.value, s->header.t_sample_ns);
      scan_.p_SinW = pose.p_BinW;
      scan_.yaw_StoW = pose.yaw;
      (void)mapper_->insertLidarScan(scan_);
      t_newest_ns = std::max(t_newest_ns, s->header.t_sample_ns);
      ++inserted;
    } else {
      ++without_pose_;
    }
    ch_.lidar.pop();
  }
  while (FramePtr* f = ch_.frames_to_mapping.front()) {
    FramePtr frame = std::move(*f);
    ch_.frames_to_mapping.pop();
    if (!stereo_ || !frame) continue;  // frames for the estimator only (lidar map)
    if (!have_pose) {
      ++without_pose_;
      continue;
    }
    const EstimatedSensorPose pose = extrapolatePose(est.value, frame->header.t_sample_ns);
    const model::CameraPose cam = model::StereoRig::leftPose(pose.p_BinW, pose.yaw);
    if (stereo_recon_->process(*frame, cam.R_CtoW, cam.p_CinW, cloud_)) {
      (void)mapper_->insertStereoCloud(cloud_);
      t_newest_ns = std::max(t_newest_ns, frame->header.t_sample_ns);
      ++inserted;
    }
  }
  if (inserted == 0) return;
  // The snapshot owns its copy of the slice (the mapper's grid changes with the next update).
  mapping::OccupancyGrid2D grid = mapper_->slice(geometry_);
  pending_ = mapping::MapSnapshot::build(std::move(grid), mapping::UnknownPolicy::kFree, t_newest_ns, ++seq_);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (update_ms_.size() < update_ms_.capacity()) update_ms_.push_back(ms);
}

void MappingTask::commit(core::TimeNs t_visible_ns) {
  (void)t_visible_ns;
  if (observed_) {
    if (!pending_) return;
    snapshot_ = std::move(pending_);
    pending_.reset();
    ch_.map_to_planning.write(snapshot_);
    ch_.map_to_telemetry.write(snapshot_);
    return;
  }
  if (!published_once_) {
    ch_.map_to_planning.write(snapshot_);
    ch_.map_to_telemetry.write(snapshot_);
    published_once_ = true;
  }
}

}  // namespace aerobat::apps
