#include "aerobat/planning/horizon_frontier_prediction_selector.hpp"

#include <limits>

#include "aerobat/planning/horizon_frontier_crossing.hpp"

namespace aerobat::planning {

FrontierPredictionSelector::FrontierPredictionSelector(const FrontierHorizonOptions& options)
    : options_(options), search_(options.search) {}

HorizonPoint FrontierPredictionSelector::select(const TimedPath& path, const HorizonContext& context) {
  const mapping::OccupancyGrid2D* grid = currentGrid(context);
  if (grid == nullptr || grid->empty() || path.empty()) return time_.select(path, context);
  const mapping::FrontierSet& frontiers = frontiersFor(context, *grid, search_, own_);
  const auto chosen = [&](const FrontierCrossing& c) {
    return context.chosen_group == mapping::FrontierSet::kNoGroup || c.group == context.chosen_group;
  };
  const std::optional<FrontierCrossing> x = findFrontierCrossing(path, *grid, frontiers, options_, chosen);
  if (!x) return time_.select(path, context);
  if (options_.max_horizon_s > 0.0 && x->t_s > options_.max_horizon_s) {
    HorizonContext capped = context;
    capped.time_horizon_s = options_.max_horizon_s;
    return time_.select(path, capped);
  }

  HorizonPoint hp;
  hp.t_s = x->t_s;
  hp.s_m = x->s_m;
  hp.p_W = path.positionAt(x->t_s);  // the intersection of the predicted-map path and the frontier
  hp.v_W = path.velocityAt(x->t_s);
  if (options_.intersection_clearance_m > 0.0 && context.map) {
    const mapping::DistanceField2D& field = context.map->distanceField();
    const double need = options_.intersection_clearance_m;
    const Eigen::Vector2d crossing = hp.p_W.head<2>();
    if (field.distance(crossing) < need) {
      // The nearest cell of the crossed group with the clearance (none: the intersection stays).
      const mapping::FrontierGroup& g = frontiers.groups[static_cast<std::size_t>(x->group)];
      double best_d2 = std::numeric_limits<double>::infinity();
      for (const mapping::CellIndex& c : g.cells) {
        const Eigen::Vector2d q = grid->cellCenter(c);
        const double d2 = (q - crossing).squaredNorm();
        if (d2 < best_d2 && field.distance(q) >= need) {
          best_d2 = d2;
          hp.p_W.head<2>() = q;
        }
      }
    }
  }
  hp.rule = HorizonRule::kFrontierIntersection;
  return hp;
}

}  // namespace aerobat::planning
