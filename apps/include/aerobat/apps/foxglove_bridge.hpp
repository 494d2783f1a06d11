#pragma once
/// \file foxglove_bridge.hpp
/// What `aerobat foxglove` makes of the DDS samples it takes: the messages of the Foxglove
/// channels (foxglove_messages.hpp), each stamped with its sample's t_sample (the publisher's
/// CLOCK_MONOTONIC; virtual run time in lockstep).
///
/// | DDS topic              | channels                                                        |
/// |------------------------|-----------------------------------------------------------------|
/// | aerobat/state/estimate | /tf (world→base_link, base_link→camera_left), estimate pose,    |
/// |                        | estimate state, covariance, at most Options::state_max_hz       |
/// | aerobat/state/truth    | truth pose, truth state, at most Options::state_max_hz          |
/// | aerobat/trajectory     | /aerobat/trajectory (knots), /aerobat/smoothed_path              |
/// | aerobat/map            | /aerobat/map (Grid), at most Options::map_max_hz, the newest     |
/// | aerobat/frontiers      | /aerobat/frontiers, with the map                                 |
/// | aerobat/camera/left    | /aerobat/camera/left (JPEG)                                      |
/// | aerobat/task_stats     | /aerobat/task_stats                                              |
/// | aerobat/events         | /aerobat/events (Log)                                            |
///
/// A plain class fed with decoded samples (no DDS entity, no socket): tests drive it with
/// hand-made samples. Nothing is encoded for a channel nobody subscribes (`wanted`), except
/// that the newest map and frontiers are kept for a subscriber to come. A sample the bridge
/// cannot trust (an image whose size disagrees with its data, frontier cells without a map)
/// is skipped and counted, never a crash.
///
/// Threads: one (the bridge's DDS loop).

#include <array>
#include <climits>
#include <cstdint>
#include <functional>
#include <vector>

#include "aerobat/apps/foxglove_messages.hpp"
#include "aerobat/apps/foxglove_server.hpp"
#include "aerobat/core/time.hpp"
#include "aerobat/dds/topics.hpp"

namespace aerobat::apps::foxglove {

/// The wire id of a channel: its index in the channel table + 1.
[[nodiscard]] constexpr std::uint32_t channelId(Channel c) noexcept { return static_cast<std::uint32_t>(c) + 1; }
/// Every channel of the table with its wire id and schema, for FoxgloveServer.
[[nodiscard]] std::vector<FoxgloveServer::Channel> serverChannels();

class FoxgloveBridge {
 public:
  struct Options {
    /// /aerobat/map and /aerobat/frontiers at most this often (wall clock): a 60 m x 40 m world
    /// at 0.1 m is a 320 kB Grid message.
    double map_max_hz = 1.0;
    /// The state channels at most this often (by t_sample): the live view decimates the 100 Hz
    /// state (the flight log keeps it whole); a screen shows no more.
    double state_max_hz = 25.0;
    int jpeg_quality = 80;
    double map_z_m = 0.0;     ///< height the grid and frontiers are drawn at
  };
  /// Whether some client reads `c` now.
  using Wanted = std::function<bool(Channel)>;

  FoxgloveBridge(Options options, Wanted wanted);

  // One sample of topic `id` (of the sample's type), taken at CLOCK_MONOTONIC `t_recv_ns`.
  void onSample(dds::TopicId id, const aerobat_msg_VehicleState& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_ControlInput& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_Trajectory& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_OccupancyGrid2D& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_Frontiers& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_TaskStats& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_Event& m, core::TimeNs t_recv_ns);
  void onSample(dds::TopicId id, const aerobat_msg_Image& m, core::TimeNs t_recv_ns);

  /// Emits the newest map and frontiers when their period has passed at `now_ns` (CLOCK_MONOTONIC).
  void flush(core::TimeNs now_ns);
  /// The messages made since the last take(), in order.
  [[nodiscard]] std::vector<FoxgloveServer::Message> take();

  /// Messages made per channel so far.
  [[nodiscard]] std::uint64_t made(Channel c) const noexcept { return made_[static_cast<std::size_t>(c)]; }
  /// Samples skipped as untrustworthy so far.
  [[nodiscard]] std::uint64_t skipped() const noexcept { return skipped_; }
  /// State samples left out by the state_max_hz decimation so far.
  [[nodiscard]] std::uint64_t decimated() const noexcept { return decimated_; }

 private:
  [[nodiscard]] bool wanted(Channel c) const { return wanted_(c); }
  void emit(Channel c, core::TimeNs t_ns, std::string payload);
  void emitMap();
  void emitFrontiers();

  /// The newest map, copied out of its loan.
  struct HeldMap {
    bool valid = false;
    core::TimeNs t_ns = 0;
    GridView view;  ///< cells point into `cells`
    std::vector<std::uint8_t> cells;
  };
  /// The newest frontiers.
  struct HeldFrontiers {
    bool valid = false;
    core::TimeNs t_ns = 0;
    std::vector<std::pair<Eigen::Vector2d, std::vector<std::array<std::int32_t, 2>>>> groups;  ///< mean, cells (col, row)
  };

  Options o_;
  Wanted wanted_;
  core::TimeNs map_period_ns_, state_period_ns_;
  core::TimeNs next_map_ns_ = 0;
  /// t_sample of the last truth / estimate sample forwarded (INT64_MIN: none yet).
  core::TimeNs last_truth_ns_ = INT64_MIN, last_estimate_ns_ = INT64_MIN;
  std::uint64_t decimated_ = 0;
  HeldMap map_;
  HeldFrontiers frontiers_;
  bool map_pending_ = false, frontiers_pending_ = false;
  std::vector<FoxgloveServer::Message> out_;
  std::array<std::uint64_t, static_cast<std::size_t>(Channel::kCount)> made_{};
  std::uint64_t skipped_ = 0;
};

}  // namespace aerobat::apps::foxglove
