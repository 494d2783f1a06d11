// Geometric front half of a planning cycle (thesis ch. 4 steps 1–2 + §4.3): distance-field
// build on a 400 × 300 grid, RRT on an L corridor, G2CBS + time parametrisation, horizon.
// Each benchmark also records per-call p50 / p99 (µs) as counters.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "aerobat/core/random.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/planning/g2cbs_smoother.hpp"
#include "aerobat/planning/horizon_time_selector.hpp"
#include "aerobat/planning/path_timed.hpp"
#include "aerobat/planning/rrt_planner.hpp"

namespace {

using aerobat::mapping::CellState;
using aerobat::mapping::MapSnapshot;
using aerobat::mapping::OccupancyGrid2D;
using aerobat::mapping::UnknownPolicy;
namespace pl = aerobat::planning;
using Clock = std::chrono::steady_clock;

/// 40 m × 30 m at 0.1 m (400 × 300 cells): an L corridor 3 m wide with a 0.5 m pillar near
/// one wall of each leg (the other side stays passable at the 0.55 m radius).
OccupancyGrid2D lCorridor400x300() {
  OccupancyGrid2D grid(400, 300, 0.1, Eigen::Vector2d::Zero(), CellState::kOccupied);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d p = grid.cellCenter(c, r);
      const bool leg1 = p.x() > 2.0 && p.x() < 36.0 && p.y() > 2.0 && p.y() < 5.0;
      const bool leg2 = p.x() > 33.0 && p.x() < 36.0 && p.y() > 2.0 && p.y() < 28.0;
      const bool pillar1 = (p - Eigen::Vector2d(18.0, 2.8)).norm() < 0.25;
      const bool pillar2 = (p - Eigen::Vector2d(34.0, 16.0)).norm() < 0.25;
      if ((leg1 || leg2) && !pillar1 && !pillar2) grid.set(c, r, CellState::kFree);
    }
  }
  return grid;
}

const Eigen::Vector3d kStart(3.5, 3.5, 1.5);
const Eigen::Vector3d kGoal(34.5, 26.5, 1.5);

/// Per-call latency percentiles as counters.
class Latencies {
 public:
  void add(Clock::duration d) { us_.push_back(std::chrono::duration<double, std::micro>(d).count()); }
  void report(benchmark::State& state) {
    if (us_.empty()) return;
    std::sort(us_.begin(), us_.end());
    const auto at = [&](double q) { return us_[std::min(us_.size() - 1, static_cast<std::size_t>(q * us_.size()))]; };
    state.counters["p50_us"] = at(0.50);
    state.counters["p99_us"] = at(0.99);
    state.counters["max_us"] = us_.back();
  }

 private:
  std::vector<double> us_;
};

void BM_DistanceFieldBuild(benchmark::State& state) {
  const OccupancyGrid2D grid = lCorridor400x300();
  Latencies lat;
  std::uint64_t seq = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    auto snap = MapSnapshot::build(grid, UnknownPolicy::kOccupied, 0, ++seq);
    lat.add(Clock::now() - t0);
    benchmark::DoNotOptimize(snap);
  }
  lat.report(state);
  state.counters["cells"] = static_cast<double>(grid.width()) * grid.height();
}
BENCHMARK(BM_DistanceFieldBuild)->Unit(benchmark::kMillisecond);

void BM_DistanceFieldQuery(benchmark::State& state) {
  const auto snap = MapSnapshot::build(lCorridor400x300(), UnknownPolicy::kOccupied, 0, 1);
  const auto& field = snap->distanceField();
  aerobat::core::Rng rng(1);
  std::vector<Eigen::Vector2d> pts(4096);
  for (auto& p : pts) p = {rng.uniform(0.0, 40.0), rng.uniform(0.0, 30.0)};
  std::size_t i = 0;
  for (auto _ : state) {
    Eigen::Vector2d g;
    benchmark::DoNotOptimize(field.distanceAndGradient(pts[i++ & 4095], &g));
  }
}
BENCHMARK(BM_DistanceFieldQuery);

pl::RrtOptions benchRrtOptions() {
  pl::RrtOptions o;
  o.time_cap_ms = 0.0;  // measure the search itself; the iteration cap (10000) ends failures
  return o;
}

void BM_RrtLCorridor(benchmark::State& state) {
  const auto snap = MapSnapshot::build(lCorridor400x300(), UnknownPolicy::kOccupied, 0, 1);
  pl::RrtPlanner planner(benchRrtOptions(), 2024);  // a new stream draw per call: new tree each time
  Latencies lat;
  double solved = 0.0;
  double iterations = 0.0;
  double waypoints = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const pl::RrtResult r = planner.plan(kStart, kGoal, *snap);
    lat.add(Clock::now() - t0);
    solved += r.status == pl::RrtStatus::kSolved ? 1.0 : 0.0;
    iterations += static_cast<double>(r.stats.iterations);
    waypoints += static_cast<double>(r.waypoints.size());
  }
  lat.report(state);
  const double n = static_cast<double>(state.iterations());
  state.counters["solved_frac"] = solved / n;
  state.counters["rrt_iters"] = iterations / n;
  state.counters["waypoints"] = waypoints / n;
}
BENCHMARK(BM_RrtLCorridor)->Unit(benchmark::kMillisecond);

/// A typical pruned RRT output in the corridor (fixed, so the benchmark is the smoothing only).
std::vector<Eigen::Vector3d> typicalWaypoints() {
  const auto snap = MapSnapshot::build(lCorridor400x300(), UnknownPolicy::kOccupied, 0, 1);
  pl::RrtPlanner planner(benchRrtOptions(), 7);
  return planner.plan(kStart, kGoal, *snap).waypoints;
}

void BM_G2cbsAndTimeParametrisation(benchmark::State& state) {
  const std::vector<Eigen::Vector3d> w = typicalWaypoints();
  const pl::PlanningOptions opt;
  const pl::G2cbsSmoother smoother(opt.smoothing);
  Latencies lat;
  double samples = 0.0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    pl::TimedPath timed(smoother.smooth(w), opt.speed);
    lat.add(Clock::now() - t0);
    samples = static_cast<double>(timed.samples().size());
    benchmark::DoNotOptimize(timed);
  }
  lat.report(state);
  state.counters["waypoints"] = static_cast<double>(w.size());
  state.counters["samples"] = samples;
}
BENCHMARK(BM_G2cbsAndTimeParametrisation)->Unit(benchmark::kMicrosecond);

/// RRT → G2CBS → time parametrisation → horizon point: the whole geometric front half.
void BM_GeometricCycle(benchmark::State& state) {
  const auto snap = MapSnapshot::build(lCorridor400x300(), UnknownPolicy::kOccupied, 0, 1);
  const pl::PlanningOptions opt;
  pl::RrtPlanner planner(benchRrtOptions(), 99);
  const pl::G2cbsSmoother smoother(opt.smoothing);
  const auto selector = pl::makeHorizonSelector(opt.horizon);
  pl::HorizonContext ctx;
  ctx.map = snap;
  ctx.goal_W = kGoal;
  ctx.time_horizon_s = opt.horizon.time_horizon_s;
  Latencies lat;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const pl::RrtResult r = planner.plan(kStart, kGoal, *snap);
    if (r.usable()) {
      const pl::TimedPath timed(smoother.smooth(r.waypoints), opt.speed);
      benchmark::DoNotOptimize(selector->select(timed, ctx));
    }
    lat.add(Clock::now() - t0);
  }
  lat.report(state);
}
BENCHMARK(BM_GeometricCycle)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
