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
/// to the truth under `estimator: truth`) — scans and frames carry no pose. The newest
/// estimate is extrapolated to each measurement's sample time with constant body velocity
/// and yaw rate (core::extrapolatePose; the two differ by one or a few sim steps) — a late
/// measurement, older than the estimate read before the newest, from the estimate read just
/// before its sample time instead (pose_history.hpp) — and the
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
#include "aerobat/apps/pose_history.hpp"
#include "aerobat/core/modes.hpp"
#include "aerobat/mapping/mapping_options.hpp"
#include "aerobat/mapping/octomap_mapper.hpp"
#include "aerobat/mapping/stereo_reconstruction.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::apps {

class MappingTask final : public middleware::Task {
 public:
  struct Options {
    core::MapMode map = core::MapMode::kKnown;
    core::SensorKind sensor = core::SensorKind::kLidar;
    MapPtr known_map;                 ///< map: known — the snapshot to publish once
    mapping::MappingOptions mapping;  ///< map: observed
    mapping::SliceGeometry slice;     ///< map: observed — the grid the tree is sliced into
    std::size_t max_updates = 0;      ///< update times kept for the summary
    mapping::FieldBuild snapshot_field = mapping::FieldBuild::kNow;  ///< map: observed (StackEnv)
  };
  struct Ports {
    middleware::MailboxReader<EstimateMsg> estimate;
    middleware::QueueReader<core::LidarScan, 64> lidar;  ///< connected for an observed LIDAR map
    middleware::QueueReader<FramePtr, 8> frames;          ///< connected for an observed stereo map
    middleware::MailboxWriter<MapPtr> to_planning;
    middleware::MailboxWriter<MapPtr> to_telemetry;
  };
  MappingTask(const middleware::TaskConfig& config, Options options, Ports ports);
  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;
  /// The observed OcTree (null for a known map); after run() only, for map.bt.
  [[nodiscard]] std::shared_ptr<const mapping::OctomapMapper> observedTree() const noexcept { return mapper_; }
  /// Wall time of each map update (insertions, slice, distance field), ms; after run() only.
  [[nodiscard]] const std::vector<double>& updateTimesMs() const noexcept { return update_ms_; }
  /// Measurements dropped for want of a valid estimate; after run() only.
  [[nodiscard]] std::uint64_t measurementsWithoutPose() const noexcept { return without_pose_; }

 private:
  void stepObserved();

  Options o_;
  Ports ports_;
  MapPtr snapshot_;
  bool published_once_ = false;
  std::shared_ptr<mapping::OctomapMapper> mapper_;
  std::unique_ptr<mapping::StereoReconstruction> stereo_recon_;
  mapping::StereoCloud cloud_;
  PoseHistory poses_;  ///< the estimates read, for the measurements' poses
  MapPtr pending_;
  std::uint64_t seq_ = 0;
  std::uint64_t without_pose_ = 0;
  std::vector<double> update_ms_;
};

}  // namespace aerobat::apps
