#include "aerobat/apps/mapping_task.hpp"

#include <algorithm>
#include <chrono>

#include <opencv2/core.hpp>

#include "aerobat/model/camera_rig.hpp"

namespace aerobat::apps {

MappingTask::MappingTask(const middleware::TaskConfig& config, Options options, Ports ports)
    : middleware::Task(config), o_(std::move(options)), ports_(std::move(ports)) {
  if (o_.map == core::MapMode::kKnown) {
    snapshot_ = o_.known_map;
    return;
  }
  mapper_ = std::make_shared<mapping::OctomapMapper>(o_.mapping.octomap);
  if (o_.sensor == core::SensorKind::kStereo) {
    stereo_recon_ = std::make_unique<mapping::StereoReconstruction>(o_.mapping.stereo);
    cv::setNumThreads(0);  // sequential on the task's own thread: see the file comment
  }
  update_ms_.reserve(o_.max_updates);
}

void MappingTask::step(core::TimeNs /*t_release_ns*/) {
  if (o_.map == core::MapMode::kObserved) stepObserved();
  // Known map: nothing to integrate; the sensor queues stay empty (the sim does not fill them).
}

void MappingTask::stepObserved() {
  const auto t0 = std::chrono::steady_clock::now();
  const auto est = ports_.estimate.read();
  const bool have_pose = est.generation > 0 && est.value.valid;
  if (have_pose) poses_.add(est.value.x, est.value.header.t_sample_ns);
  int inserted = 0;
  core::TimeNs t_newest_ns = 0;
  while (const core::LidarScan* s = ports_.lidar.front()) {
    if (have_pose) {
      const core::PoseYaw pose = poses_.poseAt(s->header.t_sample_ns);
      (void)mapper_->insertLidarScan(*s, pose.p_BinW, pose.yaw);
      t_newest_ns = std::max(t_newest_ns, s->header.t_sample_ns);
      ++inserted;
    } else {
      ++without_pose_;
    }
    ports_.lidar.pop();
  }
  while (FramePtr* f = ports_.frames.front()) {
    FramePtr frame = std::move(*f);
    ports_.frames.pop();
    if (!stereo_recon_ || !frame) continue;
    if (!have_pose) {
      ++without_pose_;
      continue;
    }
    const core::PoseYaw pose = poses_.poseAt(frame->header.t_sample_ns);
    const model::CameraPose cam = model::StereoRig::leftPose(pose.p_BinW, pose.yaw);
    // A frame that reconstructs nothing (a black one: camera_blackout) is no news: it neither
    // updates the map nor makes it younger (MapSnapshot::tSampleNs, the planner's sensing gap).
    if (stereo_recon_->process(*frame, cam.R_CtoW, cam.p_CinW, cloud_) &&
        (!cloud_.hits_W.empty() || !cloud_.free_ends_W.empty())) {
      (void)mapper_->insertStereoCloud(cloud_);
      t_newest_ns = std::max(t_newest_ns, frame->header.t_sample_ns);
      ++inserted;
    }
  }
  if (inserted == 0) return;
  // The snapshot owns its copy of the slice (the mapper's grid changes with the next update).
  mapping::OccupancyGrid2D grid = mapper_->slice(o_.slice);
  pending_ = mapping::MapSnapshot::build(std::move(grid), mapping::UnknownPolicy::kFree, t_newest_ns, ++seq_,
                                         o_.snapshot_field);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (update_ms_.size() < update_ms_.capacity()) update_ms_.push_back(ms);
}

void MappingTask::commit(core::TimeNs t_visible_ns) {
  (void)t_visible_ns;
  if (o_.map == core::MapMode::kObserved) {
    if (!pending_) return;
    snapshot_ = std::move(pending_);
    pending_.reset();
    ports_.to_planning.write(snapshot_);
    ports_.to_telemetry.write(snapshot_);
    return;
  }
  if (!published_once_) {
    ports_.to_planning.write(snapshot_);
    ports_.to_telemetry.write(snapshot_);
    published_once_ = true;
  }
}

}  // namespace aerobat::apps
