#pragma once
/// \file mapping_task.hpp
/// The `mapping` task (thesis §6.2, DESIGN.md §4).
///
/// - `map: known`: publishes the true world's occupancy as one immutable MapSnapshot (built
///   once, before the run) to planning and telemetry.
/// - `map: observed`: each cycle inserts the queued LIDAR scans (as rays) or stereo frames
///   (StereoReconstruction → planar cloud) into the OctomapMapper, slices the tree at the map
///   plane and publishes a new MapSnapshot (grid + distance field, unknown = free; the frontier
///   methods keep their trajectories in known space by their horizon point, see
///   planning_task.hpp) to planning and telemetry — every cycle in which something was
///   inserted, i.e. at the task rate (20 Hz by default, ≥ 10 Hz required).
///
/// Pose in use: the sensor pose comes from the estimate mailbox (`estimate_to_mapping`; equal
/// to the truth under `estimator: truth`), never from the sim's truth stamped in the scan or
/// frame. The newest estimate is extrapolated to each measurement's sample time with constant
/// body velocity and yaw rate (the two differ by one or a few sim steps, ≤ 50 ms), and the
/// sensor pose follows from it: the LIDAR sits at the c.o.m. with the vehicle's heading, the
/// gimballed stereo rig's left camera at StereoRig::leftPose.
///
/// OpenCV threads: the constructor calls cv::setNumThreads(0) (process-wide) for an observed
/// stereo map. StereoBM would otherwise split the rows over OpenCV's worker pool: threads of
/// normal priority, unpinned, that a SCHED_FIFO mapping thread pinned to its CPU would wait
/// on (priority inversion) and that compete with the other tasks' cores. Sequential matching
/// on the task's own thread keeps the whole update on the CPU the mission gives it; the
/// row band keeps it inside the deadline (bench_mapping).

#include <memory>
#include <vector>

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/mapping/octomap_mapper.hpp"
#include "aerobat/mapping/stereo_reconstruction.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::apps {

/// The true world as a fully known occupancy grid with its distance field.
[[nodiscard]] MapPtr knownMapSnapshot(const sim::World& world);

/// Sensor pose from an estimate extrapolated to `t_sample_ns` (constant v_B and yaw rate).
struct EstimatedSensorPose {
  Eigen::Vector3d p_BinW = Eigen::Vector3d::Zero();
  double yaw = 0.0;  ///< rad
};
[[nodiscard]] EstimatedSensorPose extrapolatePose(const EstimateMsg& estimate, core::TimeNs t_sample_ns);

class MappingTask final : public middleware::Task {
 public:
  MappingTask(const Mission& mission, Channels& channels);
  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;
  /// The latest map (any thread after run()).
  [[nodiscard]] const MapPtr& latest() const noexcept { return snapshot_; }
  /// The observed OcTree (null for a known map); after run() only, for map.bt.
  [[nodiscard]] std::shared_ptr<const mapping::OctomapMapper> observedTree() const noexcept { return mapper_; }
  /// Wall time of each map update (insertions, slice, distance field), ms; after run() only.
  [[nodiscard]] const std::vector<double>& updateTimesMs() const noexcept { return update_ms_; }
  /// Measurements dropped for want of a valid estimate; after run() only.
  [[nodiscard]] std::uint64_t measurementsWithoutPose() const noexcept { return without_pose_; }

 private:
  void stepObserved(core::TimeNs t_release_ns);

  const Mission& mission_;
  Channels& ch_;
  MapPtr snapshot_;
  bool published_once_ = false;
  bool observed_ = false;
  bool stereo_ = false;
  std::shared_ptr<mapping::OctomapMapper> mapper_;
  std::unique_ptr<mapping::StereoReconstruction> stereo_recon_;
  mapping::StereoCloud cloud_;
  core::LidarScan scan_;
  mapping::SliceGeometry geometry_;
  MapPtr pending_;
  std::uint64_t seq_ = 0;
  std::uint64_t without_pose_ = 0;
  std::vector<double> update_ms_;
};

}  // namespace aerobat::apps
