#pragma once
/// \file mapping_task.hpp
/// The `mapping` task. With `map: known` it publishes the true world's occupancy as one
/// immutable MapSnapshot (built once, before the run) to planning and telemetry every cycle;
/// the observed-map pipeline (OctoMap from LIDAR or stereo) joins here.

#include "aerobat/apps/channels.hpp"
#include "aerobat/apps/mission.hpp"
#include "aerobat/middleware/task.hpp"

namespace aerobat::apps {

/// The true world as a fully known occupancy grid with its distance field.
[[nodiscard]] MapPtr knownMapSnapshot(const sim::World& world);

class MappingTask final : public middleware::Task {
 public:
  MappingTask(const Mission& mission, Channels& channels);
  void step(core::TimeNs t_release_ns) override;
  void commit(core::TimeNs t_visible_ns) override;
  /// The latest map (any thread after run()).
  [[nodiscard]] const MapPtr& latest() const noexcept { return snapshot_; }

 private:
  Channels& ch_;
  MapPtr snapshot_;
  bool published_once_ = false;
};

}  // namespace aerobat::apps
