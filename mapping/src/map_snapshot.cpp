#include "aerobat/mapping/map_snapshot.hpp"

#include <utility>

namespace aerobat::mapping {

MapSnapshot::MapSnapshot(OccupancyGrid2D grid, UnknownPolicy policy, core::TimeNs t_sample_ns, std::uint64_t seq)
    : grid_(std::move(grid)), field_(grid_, policy), t_sample_ns_(t_sample_ns), seq_(seq) {}

std::shared_ptr<const MapSnapshot> MapSnapshot::build(OccupancyGrid2D grid, UnknownPolicy policy,
                                                      core::TimeNs t_sample_ns, std::uint64_t seq) {
  // The constructor is private; make_shared cannot reach it.
  return std::shared_ptr<const MapSnapshot>(new MapSnapshot(std::move(grid), policy, t_sample_ns, seq));
}

}  // namespace aerobat::mapping
