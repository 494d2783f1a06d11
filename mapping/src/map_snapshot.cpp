#include "aerobat/mapping/map_snapshot.hpp"

#include <stdexcept>
#include <utility>

namespace aerobat::mapping {

MapSnapshot::MapSnapshot(OccupancyGrid2D grid, UnknownPolicy policy, core::TimeNs t_sample_ns, std::uint64_t seq,
                         FieldBuild when)
    : grid_(std::move(grid)), policy_(policy), t_sample_ns_(t_sample_ns), seq_(seq) {
  if (grid_.empty()) throw std::invalid_argument("DistanceField2D: the occupancy grid is empty");
  if (when == FieldBuild::kNow) (void)distanceField();
}

const DistanceField2D& MapSnapshot::distanceField() const {
  std::call_once(field_once_, [this] { field_.emplace(grid_, policy_); });
  return *field_;
}

std::shared_ptr<const MapSnapshot> MapSnapshot::build(OccupancyGrid2D grid, UnknownPolicy policy,
                                                      core::TimeNs t_sample_ns, std::uint64_t seq, FieldBuild when) {
  // The constructor is private; make_shared cannot reach it.
  return std::shared_ptr<const MapSnapshot>(new MapSnapshot(std::move(grid), policy, t_sample_ns, seq, when));
}

}  // namespace aerobat::mapping
