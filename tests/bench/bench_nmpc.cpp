// Back half of a planning cycle (thesis ch. 4 steps 5–6) and the whole cycle: direct
// transcription cold and warm, per linear solver, TVLQR gains, and NmpcPlanner::plan, on
// problems recorded from a receding-horizon flight through an L corridor (a straight-leg
// cycle and a corner cycle), plus the distribution over every cycle of six flights; and the
// two transcription backends (planner.solver: ceres | ipopt) side by side on the problems
// recorded from whole missions (tests/data/problems, `aerobat run --record-problems`).
// DESIGN.md §7 goals: transcription p50 ≤ 10 ms, full cycle p99 ≤ 50 ms (2 shared cores).
// Each benchmark records per-call p50 / p99 / max (ms, wall clock) and p50 / p99 thread CPU
// time (the machine is shared: CPU time is what a call costs unpreempted) as counters.

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/problem_log.hpp"
#include "aerobat/control/tvlqr.hpp"
#include "aerobat/mapping/map_snapshot.hpp"
#include "aerobat/middleware/clock.hpp"
#include "aerobat/model/airframe.hpp"
#include "aerobat/model/integrator.hpp"
#include "aerobat/model/linearization.hpp"
#include "aerobat/model/trim.hpp"
#include "aerobat/planning/direct_transcription.hpp"
#include "aerobat/planning/nmpc_planner.hpp"
#include "aerobat/planning/transcription_solver.hpp"

namespace {

namespace pl = aerobat::planning;
namespace core = aerobat::core;
namespace model = aerobat::model;
namespace mapping = aerobat::mapping;
namespace control = aerobat::control;
using Clock = std::chrono::steady_clock;

std::filesystem::path sourceRoot() {
  const char* env = std::getenv("AEROBAT_SOURCE_DIR");
  return env ? std::filesystem::path(env) : std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
}

model::AirframeParams edge540() { return model::loadAirframe(sourceRoot() / "config/airframes/edge540.yaml"); }

/// 20 m × 15 m at 0.1 m: an L corridor 3 m wide (legs x ∈ [1, 16], y ∈ [1, 4] and
/// x ∈ [13, 16], y ∈ [1, 14]), as in tests/planning/nmpc_planner_test.cpp.
mapping::OccupancyGrid2D lCorridor() {
  mapping::OccupancyGrid2D grid(200, 150, 0.1, Eigen::Vector2d::Zero(), mapping::CellState::kOccupied);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const Eigen::Vector2d p = grid.cellCenter(c, r);
      const bool leg1 = p.x() > 1.0 && p.x() < 16.0 && p.y() > 1.0 && p.y() < 4.0;
      const bool leg2 = p.x() > 13.0 && p.x() < 16.0 && p.y() > 1.0 && p.y() < 14.0;
      if (leg1 || leg2) grid.set(c, r, mapping::CellState::kFree);
    }
  }
  return grid;
}

/// What PlanResult::timings are read from (the planner reads no clock of its own).
const aerobat::middleware::MonotonicClock kTimingClock;

pl::NmpcOptions benchOptions() {
  pl::NmpcOptions o;
  o.geometry.rrt.time_cap_ms = 0.0;  // iteration caps: the same work on every run
  o.geometry.rrt.max_iterations = 5000;
  return o;
}

/// One recorded cycle: its request (previous result kept alive alongside) and result.
struct Cycle {
  pl::PlanRequest request;
  std::shared_ptr<const pl::PlanResult> previous;
  pl::PlanResult result;
};

/// Flights recorded once: plan every 0.2 s, fly the policy at 100 Hz until 1 m from the goal.
struct Recording {
  model::AirframeParams airframe = edge540();
  std::shared_ptr<const mapping::MapSnapshot> map =
      mapping::MapSnapshot::build(lCorridor(), mapping::UnknownPolicy::kOccupied, 0, 1);
  Eigen::Vector3d goal{14.5, 12.5, 1.5};
  std::vector<Cycle> cycles;  ///< all flights, in order
  std::size_t straight = 0;   ///< a cycle on the first leg (x ≈ 6 m)
  std::size_t corner = 0;     ///< a cycle turning the corner

  Recording() {
    const model::FixedWingDynamics dyn(airframe);
    const model::TrimResult trim = model::trimLevelFlight(airframe, 6.0);
    control::InputLimits limits;
    limits.u_min << -airframe.limits.surface_rate_max_rad_s, airframe.limits.throttle_min;
    limits.u_max << airframe.limits.surface_rate_max_rad_s, airframe.limits.throttle_max;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      pl::NmpcPlanner planner(airframe, benchOptions(), seed);
      core::StateVector x = trim.stateAt({2.5, 2.5, 1.5}, 0.0);
      core::TimeNs t = 0;
      std::shared_ptr<const pl::PlanResult> last;
      for (int c = 0; c < 25 && (x.head<2>() - goal.head<2>()).norm() > 1.0; ++c) {
        Cycle cy;
        cy.request.t_now_ns = t;
        cy.request.x_now = x;
        cy.request.command.held_input = trim.u;
        cy.request.goal_W = goal;
        cy.request.map = map;
        cy.request.timing_clock = &kTimingClock;
        cy.previous = last;
        if (last) {
          cy.request.previous = last.get();
          cy.request.command.policy = &last->policy;
        }
        cy.result = planner.plan(cy.request);
        if (cy.result.feasible) last = std::make_shared<const pl::PlanResult>(cy.result);
        if (seed == 1 && straight == 0 && x.x() > 6.0) straight = cycles.size();
        if (seed == 1 && corner == 0 && x.y() > 3.6) corner = cycles.size();
        cycles.push_back(std::move(cy));
        for (int k = 0; k < 20 && last; ++k) {
          x = model::rk4Step(dyn, x, last->policy.evaluate(t, x, limits), 0.01, 4);
          t += 10 * core::kNsPerMs;
        }
      }
    }
  }

  /// The transcription problem of a cycle, pointing at the map again.
  [[nodiscard]] pl::TranscriptionProblem problem(std::size_t i) const {
    pl::TranscriptionProblem p = cycles[i].result.problem;
    p.field = &map->distanceField();
    return p;
  }
};

const Recording& recording() {
  static const Recording r;
  return r;
}

/// This thread's CPU time: what a call costs when nobody preempts it (the machine is shared).
Clock::duration threadCpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

/// Per-call latencies (ms) as counters: wall clock (p50_ms, p99_ms, max_ms) and thread CPU
/// time (cpu_p50_ms, cpu_p99_ms).
class Latencies {
 public:
  void start() {
    wall0_ = Clock::now();
    cpu0_ = threadCpuNow();
  }
  void stop() {
    ms_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - wall0_).count());
    cpu_ms_.push_back(std::chrono::duration<double, std::milli>(threadCpuNow() - cpu0_).count());
  }
  void report(benchmark::State& state) {
    if (ms_.empty()) return;
    std::sort(ms_.begin(), ms_.end());
    std::sort(cpu_ms_.begin(), cpu_ms_.end());
    const auto at = [](const std::vector<double>& v, double q) {
      return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
    };
    state.counters["p50_ms"] = at(ms_, 0.50);
    state.counters["p99_ms"] = at(ms_, 0.99);
    state.counters["max_ms"] = ms_.back();
    state.counters["cpu_p50_ms"] = at(cpu_ms_, 0.50);
    state.counters["cpu_p99_ms"] = at(cpu_ms_, 0.99);
  }

 private:
  Clock::time_point wall0_;
  Clock::duration cpu0_{};
  std::vector<double> ms_, cpu_ms_;
};

enum class Which { kStraight, kCorner };

std::size_t pick(Which w) { return w == Which::kStraight ? recording().straight : recording().corner; }

/// Transcription of a recorded cycle, cold (arg 0) or warm from the previous plan (arg 1).
void BM_Transcription(benchmark::State& state, Which which, pl::TranscriptionLinearSolver solver) {
  const Recording& rec = recording();
  const std::size_t i = pick(which);
  const bool warm = state.range(0) == 1;
  const pl::TranscriptionProblem p = rec.problem(i);
  const core::Trajectory* previous = warm && rec.cycles[i].previous ? &rec.cycles[i].previous->trajectory : nullptr;
  pl::NmpcOptions o = benchOptions();
  o.transcription.linear_solver = solver;
  const model::FixedWingDynamics dyn(rec.airframe);
  pl::DirectTranscription dt(dyn, o.transcription);
  Latencies lat;
  int iterations = 0;
  bool feasible = true;
  for (auto _ : state) {
    lat.start();
    pl::TranscriptionResult r = dt.solve(p, previous);
    lat.stop();
    benchmark::DoNotOptimize(r);
    iterations = r.stats.iterations;
    feasible = feasible && r.feasible;
  }
  lat.report(state);
  state.counters["lm_iterations"] = iterations;
  state.counters["feasible"] = feasible ? 1 : 0;
}

void BM_TranscriptionStraight(benchmark::State& s) {
  BM_Transcription(s, Which::kStraight, pl::TranscriptionLinearSolver::kSparseNormalCholesky);
}
void BM_TranscriptionCorner(benchmark::State& s) {
  BM_Transcription(s, Which::kCorner, pl::TranscriptionLinearSolver::kSparseNormalCholesky);
}
BENCHMARK(BM_TranscriptionStraight)->ArgName("warm")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TranscriptionCorner)->ArgName("warm")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Linear solver choice, measured on the corner cycle, cold.
void BM_TranscriptionCornerSparseEigen(benchmark::State& s) {
  BM_Transcription(s, Which::kCorner, pl::TranscriptionLinearSolver::kSparseNormalCholeskyEigen);
}
void BM_TranscriptionCornerDenseNormalCholesky(benchmark::State& s) {
  BM_Transcription(s, Which::kCorner, pl::TranscriptionLinearSolver::kDenseNormalCholesky);
}
void BM_TranscriptionCornerDenseQr(benchmark::State& s) {
  BM_Transcription(s, Which::kCorner, pl::TranscriptionLinearSolver::kDenseQr);
}
BENCHMARK(BM_TranscriptionCornerSparseEigen)->ArgName("warm")->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TranscriptionCornerDenseNormalCholesky)->ArgName("warm")->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TranscriptionCornerDenseQr)->ArgName("warm")->Arg(0)->Unit(benchmark::kMillisecond);

/// TVLQR gains along the corner cycle's trajectory (thesis weights, 10 ms RK4 and gain grid).
void BM_TvlqrGains(benchmark::State& state) {
  const Recording& rec = recording();
  const core::Trajectory& traj = rec.cycles[rec.corner].result.trajectory;
  const model::FixedWingDynamics dyn(rec.airframe);
  const control::TvlqrSolver solver(control::TvlqrOptions{});
  const control::Linearization lin = model::makeLinearization(dyn);
  Latencies lat;
  for (auto _ : state) {
    lat.start();
    control::TvlqrResult r = solver.solve(traj, lin, 1);
    lat.stop();
    benchmark::DoNotOptimize(r);
  }
  lat.report(state);
  state.counters["horizon_s"] = traj.durationS();
}
BENCHMARK(BM_TvlqrGains)->Unit(benchmark::kMillisecond);

/// A full NmpcPlanner::plan of a recorded cycle (with its previous plan: warm start and RRT
/// path reuse as in flight), or (arg 1) without one: RRT grown and a cold transcription.
void BM_NmpcCycle(benchmark::State& state, Which which) {
  const Recording& rec = recording();
  const std::size_t i = pick(which);
  pl::PlanRequest req = rec.cycles[i].request;
  if (state.range(0) == 1) {
    req.previous = nullptr;
    req.command.policy = nullptr;
  }
  pl::NmpcPlanner planner(rec.airframe, benchOptions(), 1);
  Latencies lat;
  bool feasible = true;
  for (auto _ : state) {
    lat.start();
    pl::PlanResult r = planner.plan(req);
    lat.stop();
    benchmark::DoNotOptimize(r);
    feasible = feasible && r.feasible;
  }
  lat.report(state);
  state.counters["feasible"] = feasible ? 1 : 0;
}
void BM_NmpcCycleStraight(benchmark::State& s) { BM_NmpcCycle(s, Which::kStraight); }
void BM_NmpcCycleCorner(benchmark::State& s) { BM_NmpcCycle(s, Which::kCorner); }
BENCHMARK(BM_NmpcCycleStraight)->ArgName("cold")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NmpcCycleCorner)->ArgName("cold")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// Every recorded cycle of the six flights replayed once per iteration (fresh planners per
/// flight, same seeds): the distribution a mission sees. Counters: transcription and full
/// cycle p50 / p99 / max over all cycles, feasible share, LM iterations p50 / max.
void BM_FlightCycles(benchmark::State& state) {
  const Recording& rec = recording();
  std::vector<double> tr_ms, cycle_ms, cycle_cpu_ms;
  std::vector<int> its;
  int feasible = 0;
  for (auto _ : state) {
    std::unique_ptr<pl::NmpcPlanner> planner;
    std::uint64_t seed = 0;
    for (const Cycle& c : rec.cycles) {
      if (!c.previous) planner = std::make_unique<pl::NmpcPlanner>(rec.airframe, benchOptions(), ++seed);
      const Clock::time_point t0 = Clock::now();
      const Clock::duration c0 = threadCpuNow();
      const pl::PlanResult r = planner->plan(c.request);
      cycle_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      cycle_cpu_ms.push_back(std::chrono::duration<double, std::milli>(threadCpuNow() - c0).count());
      tr_ms.push_back(r.timings.transcription_ms);
      its.push_back(r.transcription.iterations);
      feasible += r.feasible ? 1 : 0;
    }
  }
  const auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
  };
  state.counters["cycles"] = static_cast<double>(rec.cycles.size());
  state.counters["feasible_share"] = static_cast<double>(feasible) / static_cast<double>(cycle_ms.size());
  state.counters["transcription_p50_ms"] = pct(tr_ms, 0.5);
  state.counters["transcription_p99_ms"] = pct(tr_ms, 0.99);
  state.counters["cycle_p50_ms"] = pct(cycle_ms, 0.5);
  state.counters["cycle_p99_ms"] = pct(cycle_ms, 0.99);
  state.counters["cycle_max_ms"] = pct(cycle_ms, 1.0);
  state.counters["cycle_cpu_p50_ms"] = pct(cycle_cpu_ms, 0.5);
  state.counters["cycle_cpu_p99_ms"] = pct(cycle_cpu_ms, 0.99);
  std::vector<double> itd(its.begin(), its.end());
  state.counters["lm_iterations_p50"] = pct(itd, 0.5);
  state.counters["lm_iterations_max"] = pct(itd, 1.0);
}
BENCHMARK(BM_FlightCycles)->Iterations(3)->Unit(benchmark::kMillisecond);

/// A flight's recorded problems with the mission's options and airframe and each problem's
/// distance field (built once, outside the timing).
struct RecordedSet {
  aerobat::apps::ProblemLog log;
  aerobat::apps::Mission mission;
  std::vector<mapping::DistanceField2D> fields;

  explicit RecordedSet(const std::string& file)
      : log(aerobat::apps::readProblemLog(sourceRoot() / "tests/data/problems" / file)),
        mission(aerobat::apps::loadMission(sourceRoot() / log.mission, log.sets, log.seed)) {
    fields.reserve(log.problems.size());
    for (const aerobat::apps::RecordedProblem& p : log.problems) fields.push_back(p.field());
  }
};

const RecordedSet& recordedSet(const std::string& file) {
  static std::map<std::string, std::unique_ptr<RecordedSet>> sets;
  std::unique_ptr<RecordedSet>& s = sets[file];
  if (!s) s = std::make_unique<RecordedSet>(file);
  return *s;
}

/// Every recorded problem of `file` solved once per iteration by `backend` with the mission's
/// transcription options (as replayed by tests/integration/recorded_problems_test.cpp): cold
/// (every problem from the cold seed) or warm (with the flight's warm start where it had one,
/// as in flight; the default-mission log has none, so its warm rows solve what its cold rows
/// do), without or with (`cost`) the visibility cost of eq. 5.2. Counters over all solves:
/// success_rate (fraction feasible), iterations (mean; Ceres LM or Ipopt iterations, cost
/// phase included), p50_ms / p99_ms / max_ms (wall clock per solve), cpu_p50_ms / cpu_p99_ms
/// (thread CPU time), vx_mps (mean forward speed v_B,x at knots 1..N of the feasible results:
/// the backends find different feasible points); with the cost, visibility (mean Σσ of the
/// feasible results) and visibility_gain (its ratio to the mean Σσ of their first feasible
/// iterates).
void BM_RecordedProblems(benchmark::State& state, const std::string& file, pl::TranscriptionBackend backend,
                         bool warm, bool cost) {
  const RecordedSet& set = recordedSet(file);
  pl::TranscriptionOptions o = set.mission.nmpc.transcription;
  o.solver = backend;
  o.visibility.enabled = cost;
  const model::FixedWingDynamics dyn(set.mission.airframe);
  const std::unique_ptr<pl::TranscriptionSolver> solver = pl::makeTranscriptionSolver(dyn, o);
  Latencies lat;
  long solves = 0, feasible = 0, iterations = 0;
  double visibility = 0.0, first_feasible = 0.0, vx_sum = 0.0;
  long vx_n = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < set.log.problems.size(); ++i) {
      const aerobat::apps::RecordedProblem& p = set.log.problems[i];
      pl::TranscriptionProblem prob = p.problem;
      prob.field = &set.fields[i];
      const core::Trajectory* seed = warm && !p.warm_start.empty() ? &p.warm_start : nullptr;
      lat.start();
      const pl::TranscriptionResult r = solver->solve(prob, seed);
      lat.stop();
      benchmark::DoNotOptimize(r);
      ++solves;
      feasible += r.feasible ? 1 : 0;
      iterations += r.stats.iterations;
      if (r.feasible) {
        for (std::size_t k = 1; k < r.trajectory.x.size(); ++k) vx_sum += r.trajectory.x[k][core::sx::kVel];
        vx_n += static_cast<long>(r.trajectory.x.size()) - 1;
        visibility += r.stats.visibility;
        first_feasible += r.stats.visibility_first_feasible;
      }
    }
  }
  lat.report(state);
  state.counters["problems"] = static_cast<double>(set.log.problems.size());
  state.counters["success_rate"] = static_cast<double>(feasible) / static_cast<double>(std::max(1L, solves));
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(std::max(1L, solves));
  state.counters["vx_mps"] = vx_sum / static_cast<double>(std::max(1L, vx_n));
  if (cost) {
    state.counters["visibility"] = visibility / static_cast<double>(std::max(1L, feasible));
    state.counters["visibility_gain"] = first_feasible > 0.0 ? visibility / first_feasible : 0.0;
  }
}

/// BM_RecordedProblems/<flight>/<backend>/<cold|warm>[/cost], three replays each.
const bool kRecordedRegistered = [] {
  for (const bool cost : {false, true}) {
    for (const char* flight : {"hallway_ukf_s1", "default_s1_10s"}) {
      for (const auto& [backend, name] : pl::kTranscriptionBackendNames) {
        for (const bool warm : {false, true}) {
          const std::string label = std::string("BM_RecordedProblems/") + flight + "/" + name +
                                    (warm ? "/warm" : "/cold") + (cost ? "/cost" : "");
          benchmark::RegisterBenchmark(label.c_str(), BM_RecordedProblems, std::string(flight) + ".jsonl", backend,
                                       warm, cost)
              ->Iterations(3)
              ->Unit(benchmark::kMillisecond);
        }
      }
    }
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
