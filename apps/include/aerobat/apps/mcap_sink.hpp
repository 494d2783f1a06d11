#pragma once
/// \file mcap_sink.hpp
/// The flight recorder's MCAP sink: `DIR/flight.mcap`, the whole flight on the channels of the
/// Foxglove view (foxglove_messages.hpp), so that opening the file in Foxglove shows what the
/// live bridge shows, at full rate:
///
///   /aerobat/state/truth, /aerobat/state/truth/pose    one per truth sample (= trajectory.csv rows)
///   /aerobat/state/estimate, …/pose, …/covariance     one per estimate
///   /tf                                                two per estimate: world → base_link and
///                                                      the gimballed base_link → camera_left
///   /aerobat/trajectory, /aerobat/smoothed_path        one per planning cycle (= plans.csv rows;
///                                                      an infeasible cycle changes nothing drawn)
///   /aerobat/events                                    one per event (= events.jsonl rows)
///   /aerobat/map, /aerobat/frontiers                   the map snapshots, at most flight_log.map_hz
///   /aerobat/task_stats                                as the recorder receives them
///   /aerobat/camera/left                               the left camera at ≤ flight_log.camera_hz, JPEG
///                                                      (when frames are rendered: ukf or stereo map)
///
/// Message log times are run time (ns since the executor's epoch), so a lockstep flight's file
/// has the flight's times, not the machine's. Every channel is advertised up front, even one
/// that gets no message in a run (e.g. the camera without rendered frames).
///
/// Crash safety (mcap_writer.hpp): the current chunk is written once it holds
/// `flush_period` of wall time or its size limit; after a SIGKILL a streaming reader reads
/// every message of every chunk written, i.e. all but the last flush period.
///
/// Threads: the recorder's thread only.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "aerobat/apps/flight_recorder.hpp"
#include "aerobat/apps/foxglove_messages.hpp"
#include "aerobat/mapping/frontier_search.hpp"
#include "aerobat/mcap/mcap_writer.hpp"

namespace aerobat::apps {

struct McapSinkOptions {
  mcap::Compression compression = mcap::Compression::kZstd;
  double map_hz = 2.0;                   ///< map and frontier messages, at most this often (run time)
  std::chrono::milliseconds flush_period{1000};  ///< wall time a written message may wait in memory
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  ///< for goal_distance_m
  double map_z_m = 1.5;                  ///< height the 2D map and frontiers are drawn at
  mcap::KeyValueMap run_metadata;        ///< the `run` metadata record (mission, seed, ...)
};

class McapSink final : public RecordSink {
 public:
  /// Create `path` and advertise every channel. Throws std::runtime_error naming the file.
  McapSink(const std::filesystem::path& path, McapSinkOptions options);
  ~McapSink() override;
  McapSink(const McapSink&) = delete;
  McapSink& operator=(const McapSink&) = delete;

  void write(const RecordBatch& batch) noexcept override;
  void finish() override;

 private:
  void writeBatch(const RecordBatch& batch);
  void put(foxglove::Channel c, core::TimeNs t_ns, const std::string& message);
  void writeMap(const mapping::MapSnapshot& map);

  std::filesystem::path path_;
  McapSinkOptions o_;
  std::unique_ptr<mcap::McapWriter> writer_;
  std::array<std::uint16_t, static_cast<std::size_t>(foxglove::Channel::kCount)> channel_ids_{};
  std::array<std::uint32_t, static_cast<std::size_t>(foxglove::Channel::kCount)> sequence_{};
  std::string error_;  ///< the first failure (reported by finish())
  std::chrono::steady_clock::time_point next_flush_;
  core::TimeNs next_map_ns_ = 0;
  core::TimeNs map_period_ns_;
  Eigen::Vector2d vehicle_xy_ = Eigen::Vector2d::Zero();  ///< latest estimate (or truth) position
  mapping::FrontierSearch frontier_search_;
  mapping::FrontierSet frontier_set_;
};

}  // namespace aerobat::apps
