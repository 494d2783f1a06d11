#include "aerobat/planning/horizon_frontier_midpoint_selector.hpp"

#include "aerobat/planning/horizon_frontier_crossing.hpp"

namespace aerobat::planning {

FrontierMidpointSelector::FrontierMidpointSelector(const FrontierHorizonOptions& options)
    : options_(options), search_(options.search) {}

HorizonPoint FrontierMidpointSelector::select(const TimedPath& path, const HorizonContext& context) {
  const mapping::OccupancyGrid2D* grid = currentGrid(context);
  if (grid == nullptr || grid->empty() || path.empty()) return time_.select(path, context);
  const mapping::FrontierSet& frontiers = frontiersFor(context, *grid, search_, own_);
  const Eigen::Vector2d p0 = context.p_vehicle_W.head<2>();
  const auto ahead = [&](const FrontierCrossing& c) {
    const Eigen::Vector2d d = path.positionAt(c.t_s).head<2>() - p0;
    if (d.norm() < 1e-6) return false;
    const Eigen::Vector2d mean = frontiers.groups[static_cast<std::size_t>(c.group)].mean_W;
    if (context.chosen_group != mapping::FrontierSet::kNoGroup && c.group != context.chosen_group) return false;
    return (mean - p0).dot(d.normalized()) >= options_.min_midpoint_ahead_m;
  };
  const std::optional<FrontierCrossing> x = findFrontierCrossing(path, *grid, frontiers, options_, ahead);
  if (!x) return time_.select(path, context);  // Algorithm 3: no intersection → time horizon
  if (options_.max_horizon_s > 0.0 && x->t_s > options_.max_horizon_s) {
    HorizonContext capped = context;
    capped.time_horizon_s = options_.max_horizon_s;
    return time_.select(path, capped);
  }

  const mapping::FrontierGroup& g = frontiers.groups[static_cast<std::size_t>(x->group)];
  Eigen::Vector2d target = g.mean_W;
  if (grid->at(grid->worldToCell(target)) != mapping::CellState::kFree) target = grid->cellCenter(g.nearest_to_mean);
  HorizonPoint hp;
  hp.t_s = x->t_s;
  hp.s_m = x->s_m;
  hp.p_W = Eigen::Vector3d(target.x(), target.y(), path.positionAt(x->t_s).z());
  hp.v_W = path.velocityAt(x->t_s);
  hp.rule = HorizonRule::kFrontierMidpoint;
  return hp;
}

}  // namespace aerobat::planning
