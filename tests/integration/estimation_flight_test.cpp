// Closed loop with the stack's own estimate (thesis §5.2.2, §5.2.3): lockstep flights of the
// known-map hallway where control and planning fly on S-UKF-LG, the default mission (the lap
// on the estimate in an observed stereo map), the IMU-only baseline for comparison, and the
// divergence path (event, re-initialisation from the last healthy estimate).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/run_command.hpp"
#include "aerobat/apps/run_outputs.hpp"
#include "aerobat/planning/planning_options.hpp"

#include "integration_support.hpp"

namespace aerobat::apps {
namespace {

using test::sourceDir;
using test::hallway;

RunArgs lockstep() {
  RunArgs args;
  args.clock = core::ClockKind::kLockstep;
  args.quiet = true;
  return args;
}

/// Position error of each published estimate against the truth at its sample time.
struct ErrorSeries {
  std::vector<double> t_s, err_m, sigma3_m;
};

ErrorSeries errors(const FlightLog& log) {
  ErrorSeries out;
  std::size_t ti = 0;
  for (const auto& e : log.estimates) {
    while (ti + 1 < log.truth.size() && log.truth[ti + 1].header.t_sample_ns <= e.header.t_sample_ns) ++ti;
    if (log.truth.empty() || log.truth[ti].header.t_sample_ns != e.header.t_sample_ns) continue;
    out.t_s.push_back(core::nsToSeconds(e.header.t_sample_ns));
    out.err_m.push_back((e.x.head<3>() - log.truth[ti].x.head<3>()).norm());
    out.sigma3_m.push_back(3.0 * std::sqrt(e.cov_diag.tail<3>().sum()));
  }
  return out;
}

/// RMS of the error over [0, t_end_s].
double rmsUntil(const ErrorSeries& s, double t_end_s) {
  double sq = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.t_s.size() && s.t_s[i] <= t_end_s; ++i, ++n) sq += s.err_m[i] * s.err_m[i];
  return n ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
}

double errorAt(const ErrorSeries& s, double t_s) {
  const auto it = std::lower_bound(s.t_s.begin(), s.t_s.end(), t_s - 1e-9);
  return it == s.t_s.end() ? s.err_m.back() : s.err_m[static_cast<std::size_t>(it - s.t_s.begin())];
}

TEST(EstimationFlight, UkfHallwayReachesTheGoalWithBoundedPositionError) {
  const Mission m = loadMission(hallway(), {"estimator=ukf"}, 1);
  FlightLog log;
  const RunSummary s = flyMission(m, lockstep(), &log);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);
  EXPECT_TRUE(s.success);
  EXPECT_EQ(s.estimator, core::EstimatorKind::kUkf);
  EXPECT_EQ(s.divergences, 0u);
  EXPECT_EQ(s.frames_dropped, 0u);
  // The bounds leave a margin over the measured figures (docs/estimation.md, the test flights)
  // for other machines' floating point.
  EXPECT_GT(s.position_rmse_m, 0.0) << "the estimate is not the truth";
  EXPECT_LT(s.position_rmse_m, 0.35);
  EXPECT_LT(s.final_position_error_m, 0.6);
  // Every estimate was published with a covariance; the error stays within a few sigma.
  const ErrorSeries e = errors(log);
  ASSERT_GT(e.t_s.size(), 500u);
  std::size_t outside = 0;
  for (std::size_t i = 0; i < e.t_s.size(); ++i) {
    ASSERT_GT(e.sigma3_m[i], 0.0) << "t " << e.t_s[i];
    if (e.err_m[i] > 2.0 * e.sigma3_m[i]) ++outside;
  }
  EXPECT_LT(outside, e.t_s.size() / 10) << "error beyond 2 x 3 sigma in more than 10 % of the flight";
}

TEST(EstimationFlight, DefaultMissionFliesTheLapOnStereoAloneInAMapItBuilds) {
  // config/missions/default.yaml: the circuit's 165 m lap on the S-UKF-LG estimate, in an
  // OctoMap built from the stereo camera on that estimate, with the frontier horizon. The map
  // lives in the estimate's frame, so the drift that makes a known-map lap fail is largely
  // shared by map and vehicle (docs/results.md, the default mission; this seed's figures in
  // docs/estimation.md, the test flights).
  const Mission m = loadMission(sourceDir() / "config/missions/default.yaml", {}, 1);
  ASSERT_EQ(m.estimator, core::EstimatorKind::kUkf);
  ASSERT_EQ(m.sensor, core::SensorKind::kStereo);
  ASSERT_EQ(m.map, core::MapMode::kObserved);
  ASSERT_EQ(m.nmpc.geometry.horizon.method, planning::HorizonMethod::kFrontierPrediction);
  FlightLog log;
  const RunSummary s = flyMission(m, lockstep(), &log);
  std::printf("default mission seed 1: %s after %.2f s, RMSE %.3f m, final %.3f m, %lld/%lld feasible\n",
              std::string(core::name(s.outcome)).c_str(), s.flight_time_s, s.position_rmse_m, s.final_position_error_m, s.feasible, s.solves);
  EXPECT_EQ(s.outcome, core::Outcome::kReached);
  EXPECT_GT(s.flight_time_s, 30.0) << "the sustained run of issue 6";
  EXPECT_EQ(s.divergences, 0u);
  EXPECT_EQ(s.frames_dropped, 0u);
  EXPECT_GT(s.position_rmse_m, 0.0) << "flown on the estimate, not the truth";
  EXPECT_LT(s.position_rmse_m, 0.6);
  EXPECT_GE(s.map_updates, static_cast<long long>(15.0 * s.flight_time_s)) << "the map kept up with the flight";
  EXPECT_GE(s.feasible * 10, s.solves * 9) << "at least 90 % of the solves feasible";
}

TEST(EstimationFlight, ImuOnlyErrorGrowsFarBeyondUkfOverTheSameFlight) {
  const Mission ukf_m = loadMission(hallway(), {"estimator=ukf", "time_limit_s=6"}, 2);
  const Mission imu_m = loadMission(hallway(), {"estimator=imu", "time_limit_s=6"}, 2);
  FlightLog ukf_log, imu_log;
  const RunSummary ukf = flyMission(ukf_m, lockstep(), &ukf_log);
  const RunSummary imu = flyMission(imu_m, lockstep(), &imu_log);
  EXPECT_EQ(imu.estimator, core::EstimatorKind::kImu);
  const ErrorSeries eu = errors(ukf_log), ei = errors(imu_log);
  ASSERT_FALSE(eu.t_s.empty());
  ASSERT_FALSE(ei.t_s.empty());
  // Same seed: same start, same IMU noise until the flights part. Compare over the time both
  // flew (the IMU-only flight hits a wall first; figures in docs/estimation.md, the test flights).
  const double t_common = std::min(eu.t_s.back(), ei.t_s.back());
  ASSERT_GT(t_common, 1.5);
  EXPECT_GT(rmsUntil(ei, t_common), 3.0 * rmsUntil(eu, t_common));
  EXPECT_GT(errorAt(ei, t_common), 5.0 * errorAt(eu, t_common));
  // The dead reckoning keeps no covariance; S-UKF-LG's stays bounded while it is fed.
  EXPECT_DOUBLE_EQ(ei.sigma3_m.back(), 0.0);
  EXPECT_LT(eu.sigma3_m.back(), 3.0);
}

TEST(EstimationFlight, DivergenceIsAnEventAndTheFilterRestartsFromItsLastHealthyEstimate) {
  // A position-sigma limit the VIO (position unobservable in absolute terms) crosses within
  // seconds: each crossing is a divergence.
  const Mission m =
      loadMission(hallway(), {"estimator=ukf", "time_limit_s=4", "estimation.divergence_position_sigma_m=0.1"}, 3);
  FlightLog log;
  const RunSummary s = flyMission(m, lockstep(), &log);
  ASSERT_GE(s.divergences, 1u);
  std::vector<core::Event> resets;
  for (const auto& ev : log.events) {
    if (ev.kind == core::EventKind::kEstimatorReset) resets.push_back(ev);
  }
  EXPECT_EQ(resets.size(), s.divergences);
  EXPECT_NE(summaryJson(s).find("\"divergences\":" + std::to_string(s.divergences)), std::string::npos);
  // After each reset the estimate continues from where it was (no jump to the truth) and its
  // covariance starts again from the configured initial one.
  const ErrorSeries e = errors(log);
  const double sigma0 = 3.0 * std::sqrt(3.0) * m.estimation.initial_position_sigma;
  for (const auto& ev : resets) {
    const double t = core::nsToSeconds(ev.t_ns);
    // The first estimate published after the reset: its covariance dropped (log order; its time
    // is the last healthy estimate's, so it may repeat the previous one's).
    std::size_t i = 1;
    while (i < e.t_s.size() && !(std::abs(e.t_s[i] - t) <= 0.021 && e.sigma3_m[i] < 0.9 * e.sigma3_m[i - 1])) ++i;
    ASSERT_LT(i, e.t_s.size()) << "no covariance reset near " << t << " s";
    EXPECT_NEAR(e.err_m[i], e.err_m[i - 1], 0.05) << "reset at " << t << " s";
    EXPECT_GT(e.err_m[i], 1e-4) << "reset at " << t << " s looks like a copy of the truth";
    EXPECT_NEAR(e.sigma3_m[i], sigma0, 0.2 * sigma0) << "reset at " << t << " s";
  }
  EXPECT_TRUE(std::all_of(e.err_m.begin(), e.err_m.end(), [](double v) { return std::isfinite(v); }));
}

TEST(EstimationFlight, UkfRunsOnTheRealtimeExecutorThreads) {
  // The threaded wiring (sim -> IMU/frame queues -> estimation -> mailboxes), for TSan; counts
  // only, with wide margins (the machine is shared).
  const Mission m = loadMission(hallway(), {"estimator=ukf", "time_limit_s=1.5"}, 4);
  RunArgs args;
  args.clock = core::ClockKind::kRealtime;
  args.quiet = true;
  FlightLog log;
  const RunSummary s = flyMission(m, args, &log);
  EXPECT_NE(s.outcome, core::Outcome::kAborted);
  const auto est = std::find_if(s.tasks.begin(), s.tasks.end(), [](const auto& t) { return t.name == "estimation"; });
  ASSERT_NE(est, s.tasks.end());
  std::printf("%s after %.2f s: estimation %lu cycles, %zu estimates published\n", std::string(core::name(s.outcome)).c_str(), s.flight_time_s,
              static_cast<unsigned long>(est->cycles), log.estimates.size());
  // 150 releases in 1.5 s; under TSan a frame cycle takes longer than many periods (overruns).
  EXPECT_GE(est->cycles, 5u);
  // Under a sanitizer with other tests beside it a frame update takes far longer than the
  // period: the vehicle flies on stale estimates and collides early with few estimates
  // published (docs/benchmarks.md, timing under sanitizers). There the test is for the race
  // detector, and one delivered estimate proves the wiring; the release build asserts the count.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
  constexpr std::size_t kMinEstimates = 1;
#else
  constexpr std::size_t kMinEstimates = 5;
#endif
  ASSERT_GE(log.estimates.size(), kMinEstimates);
  std::size_t with_cov = 0;
  for (const auto& e : log.estimates) with_cov += e.valid && e.cov_diag.tail<3>().minCoeff() > 0.0 ? 1 : 0;
  EXPECT_EQ(with_cov, log.estimates.size()) << "every published estimate is valid and has a covariance";
}

}  // namespace
}  // namespace aerobat::apps
