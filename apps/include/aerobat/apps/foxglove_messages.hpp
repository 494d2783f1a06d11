#pragma once
/// \file foxglove_messages.hpp
/// The channels aerobat shows in Foxglove and their messages, as JSON text with Foxglove's
/// well-known schemas (https://docs.foxglove.dev/docs/sdk/schemas) or aerobat's own plottable
/// ones. One table, two users: the flight log (`flight.mcap`, McapSink) and the live bridge
/// (`aerobat foxglove`) advertise the same topics with the same schemas and encode messages
/// with the same functions, so a recorded flight and a live one look the same.
///
/// Frames: `world` (W, REP-103: x, y horizontal, z up — DESIGN.md §3, no conversion),
/// `base_link` (B, x forward, y left, z up: FLU, no conversion) and `camera_left` (optical:
/// x right, y down, z forward, as Foxglove projects images). Times are ns on the caller's clock
/// (run time in the flight log, the publisher's CLOCK_MONOTONIC in the live view), written as
/// Foxglove's {sec, nsec}.
///
/// The functions take plain values, not the stack's messages, so the bridge can feed them
/// from DDS samples and the recorder from the tasks' records. They allocate (JSON text); use
/// them off the real-time tasks (telemetry's recorder thread, the bridge process).

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aerobat/core/event.hpp"
#include "aerobat/core/time.hpp"
#include "aerobat/core/vehicle_state.hpp"

namespace aerobat::apps::foxglove {

inline constexpr std::string_view kWorldFrame = "world";
inline constexpr std::string_view kBodyFrame = "base_link";
inline constexpr std::string_view kCameraFrame = "camera_left";

/// Every channel, in advertising order.
enum class Channel : std::uint8_t {
  kTf,              ///< foxglove.FrameTransform: world→base_link (estimate) and base_link→camera_left
  kTruthPose,       ///< foxglove.PoseInFrame: the true pose in world
  kEstimatePose,    ///< foxglove.PoseInFrame: the estimated pose in world
  kTruthState,      ///< aerobat.VehicleState: the true state as named numbers (Plot panel)
  kEstimateState,   ///< aerobat.VehicleState: the estimated state as named numbers
  kCovariance,      ///< aerobat.Covariance: the estimate's standard deviations (Plot panel)
  kTrajectory,      ///< foxglove.SceneUpdate: the planned trajectory (a line, green; red when infeasible)
  kSmoothedPath,    ///< foxglove.SceneUpdate: the G2CBS-smoothed RRT path (a line, orange)
  kMap,             ///< foxglove.Grid: the 2D occupancy slice (free 0, unknown 50, occupied 100)
  kFrontiers,       ///< foxglove.SceneUpdate: frontier cells and their means
  kCameraLeft,      ///< foxglove.CompressedImage: the left camera, JPEG
  kTaskStats,       ///< aerobat.TaskStats: every task's rate, misses, exec percentiles (Plot panel)
  kEvents,          ///< foxglove.Log: deadline misses, infeasible plans, collision, goal, faults
  kCount
};

struct ChannelInfo {
  Channel channel;
  std::string_view topic;        ///< e.g. "/aerobat/state/estimate/pose"
  std::string_view schema_name;  ///< e.g. "foxglove.PoseInFrame"
};

/// The channels in advertising order (index = static_cast<size_t>(Channel)).
[[nodiscard]] std::span<const ChannelInfo> channels() noexcept;
[[nodiscard]] const ChannelInfo& channelInfo(Channel c) noexcept;
/// The channel's JSON Schema (draft 7) text; messages of the channel validate against it.
[[nodiscard]] const std::string& schemaText(Channel c);
inline constexpr std::string_view kSchemaEncoding = "jsonschema";
inline constexpr std::string_view kMessageEncoding = "json";

/// R_BtoW of a state's z-y-x Euler angles as a unit quaternion.
[[nodiscard]] Eigen::Quaterniond attitude(const core::StateVector& x);

/// foxglove.FrameTransform `parent` → `child` (child's origin and axes in the parent frame).
[[nodiscard]] std::string frameTransform(core::TimeNs t_ns, std::string_view parent, std::string_view child,
                                         const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation);
/// base_link → camera_left of aerobat's gimballed stereo camera (model/camera_rig.hpp): the
/// left camera sits at the vehicle position, level, looking along the yaw of state `x`, so
/// the transform undoes the body's roll and pitch (a body-fixed camera transform would hold only in
/// level flight).
[[nodiscard]] std::string gimbalCameraTransform(core::TimeNs t_ns, const core::StateVector& x);
/// foxglove.PoseInFrame in world.
[[nodiscard]] std::string poseInFrame(core::TimeNs t_ns, const core::StateVector& x);
/// aerobat.VehicleState: position, Euler angles (deg), deflections (deg), thrust, body
/// velocity, body rates (deg/s), speed; clearance and goal distance (null when NaN).
[[nodiscard]] std::string vehicleState(core::TimeNs t_ns, const core::StateVector& x, bool valid,
                                       double clearance_m, double goal_distance_m);
/// aerobat.Covariance from the variances of [attitude (rad²), velocity, position]: standard
/// deviations (attitude in deg) per axis.
[[nodiscard]] std::string covariance(core::TimeNs t_ns, const Eigen::Matrix<double, 9, 1>& cov_diag);

/// RGBA in [0, 1].
struct Color {
  double r = 0, g = 0, b = 0, a = 1;
};
inline constexpr Color kPlanColor{0.1, 0.8, 0.2, 1.0};
inline constexpr Color kInfeasiblePlanColor{0.9, 0.1, 0.1, 1.0};
inline constexpr Color kSmoothedPathColor{1.0, 0.55, 0.0, 1.0};
inline constexpr Color kFrontierColor{0.2, 0.4, 1.0, 1.0};

/// foxglove.SceneUpdate replacing entity `id` in world with one line strip through `points`.
/// Empty `points` (an infeasible planning cycle: control keeps the previous plan) give an
/// update that changes nothing, so what is drawn stays.
[[nodiscard]] std::string lineStrip(core::TimeNs t_ns, std::string_view id, std::span<const Eigen::Vector3d> points,
                                    Color color, double thickness_m);

/// A 2D occupancy grid as DESIGN.md §6's aerobat/map carries it: row-major, row 0 at the
/// bottom (lowest y), cells 0 unknown, 1 free, 2 occupied.
struct GridView {
  int width = 0;
  int height = 0;
  double resolution = 0.0;  ///< m per cell
  double origin_x = 0.0, origin_y = 0.0;  ///< corner of cell (0, 0) in world, m
  double z = 0.0;           ///< the slice's height, m (where the grid is drawn)
  std::span<const std::uint8_t> cells;
};
/// foxglove.Grid with one UINT8 field `occupancy`: free 0, unknown 50, occupied 100.
[[nodiscard]] std::string grid(core::TimeNs t_ns, const GridView& g);

/// One frontier: its cells' centres and its mean, in world (z = the map slice's height).
struct FrontierView {
  Eigen::Vector2d mean_W = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> cells_W;
};
/// foxglove.SceneUpdate replacing entity "frontiers": a cube per frontier cell, a sphere per mean.
[[nodiscard]] std::string frontiers(core::TimeNs t_ns, std::span<const FrontierView> groups, double cell_size_m,
                                    double z);

/// JPEG bytes of a mono8 image (`stride` bytes per row); `quality` 0–100. Empty on failure.
[[nodiscard]] std::vector<std::uint8_t> encodeJpeg(int width, int height, int stride,
                                                   std::span<const std::uint8_t> pixels, int quality = 80);
/// foxglove.CompressedImage in camera_left, format "jpeg".
[[nodiscard]] std::string compressedImage(core::TimeNs t_ns, std::span<const std::uint8_t> jpeg);

/// One task's statistics (middleware::TaskStatsSnapshot's figures, µs).
struct TaskStatView {
  std::string_view name;
  double rate_hz = 0, deadline_ms = 0;
  std::uint64_t cycles = 0, deadline_misses = 0, overruns = 0;
  double exec_p50_us = 0, exec_p99_us = 0, exec_max_us = 0, jitter_p99_us = 0;
};
/// aerobat.TaskStats: `tasks` keyed by task name, so a Plot panel path reads
/// `/aerobat/task_stats.tasks.planning.exec_p99_ms`.
[[nodiscard]] std::string taskStats(core::TimeNs t_ns, std::span<const TaskStatView> tasks);

/// An event as aerobat/events carries it.
struct EventView {
  core::TimeNs t_ns = 0;
  std::string_view kind;  ///< core::eventKindName
  std::string_view task;
  std::uint64_t cycle = 0;
  double value = 0.0;
  std::string_view detail;
};
/// foxglove.Log: level WARNING for misses, overruns, infeasible plans and faults, ERROR for a
/// collision, estimator reset or abort, INFO otherwise; `name` is the task, the message says
/// kind, cycle, value and detail.
[[nodiscard]] std::string log(const EventView& e);
/// An EventView of `e` (views into `e`).
[[nodiscard]] EventView eventView(const core::Event& e);

}  // namespace aerobat::apps::foxglove
