#include "aerobat/apps/mapping_task.hpp"

namespace aerobat::apps {

MapPtr knownMapSnapshot(const sim::World& world) {
  auto grid = mapping::OccupancyGrid2D::fromOccupancy(world.width(), world.height(), world.resolution(),
                                                      world.origin(), world.occupancy());
  return mapping::MapSnapshot::build(std::move(grid), mapping::UnknownPolicy::kOccupied, 0, 1);
}

MappingTask::MappingTask(const Mission& mission, Channels& channels)
    : middleware::Task(mission.task("mapping")), ch_(channels), snapshot_(knownMapSnapshot(*mission.world)) {}

void MappingTask::step(core::TimeNs t_release_ns) {
  (void)t_release_ns;
  // Known map: nothing to integrate; the sensor queues stay empty (the sim does not fill them).
}

void MappingTask::commit(core::TimeNs t_visible_ns) {
  (void)t_visible_ns;
  if (!published_once_) {
    ch_.map_to_planning.write(snapshot_);
    ch_.map_to_telemetry.write(snapshot_);
    published_once_ = true;
  }
}

}  // namespace aerobat::apps
