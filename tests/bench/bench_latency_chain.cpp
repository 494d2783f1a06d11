// End-to-end latency chain inside the process (issue #6): IMU sample -> estimate -> control
// command, from the stamps every message carries (DESIGN.md §3). One realtime flight of the
// hallway mission (known map, DDS off so only the stack runs; AEROBAT_CHAIN_SECONDS sets its
// length, default 10 s) per benchmark:
//   estimate_*: estimate t_publish - t_sample (IMU/truth sample -> estimate visible)
//   command_*:  command t_publish - t_sample  (IMU/truth sample -> command visible)
// with the truth pass-through (estimator: truth) and the IMU dead reckoning (estimator: imu).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "aerobat/apps/mission.hpp"
#include "aerobat/apps/run_command.hpp"

namespace {

using aerobat::core::TimeNs;
using namespace aerobat::apps;

double percentileUs(std::vector<TimeNs> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return static_cast<double>(v[k]) / 1e3;
}

void BM_ImuToCommandLatency(benchmark::State& state, const char* estimator) {
  const char* secs = std::getenv("AEROBAT_CHAIN_SECONDS");
  const std::string limit = std::string("time_limit_s=") + (secs ? secs : "10");
  const Mission m = loadMission(std::string(AEROBAT_SOURCE_DIR) + "/config/missions/hallway.yaml",
                                {limit, std::string("estimator=") + estimator});
  RunArgs args;
  args.clock = aerobat::core::ClockKind::kRealtime;
  args.quiet = true;
  args.no_dds = true;
  for (auto _ : state) {
    FlightLog log;
    const RunSummary s = flyMission(m, args, &log);
    std::vector<TimeNs> est, cmd;
    for (const auto& e : log.estimates) est.push_back(e.header.t_publish_ns - e.header.t_sample_ns);
    for (const auto& c : log.commands) cmd.push_back(c.header.t_publish_ns - c.header.t_sample_ns);
    state.counters["flight_s"] = s.flight_time_s;
    state.counters["samples"] = static_cast<double>(cmd.size());
    state.counters["estimate_p50_us"] = percentileUs(est, 0.50);
    state.counters["estimate_p99_us"] = percentileUs(est, 0.99);
    state.counters["estimate_max_us"] = percentileUs(est, 1.0);
    state.counters["command_p50_us"] = percentileUs(cmd, 0.50);
    state.counters["command_p99_us"] = percentileUs(cmd, 0.99);
    state.counters["command_max_us"] = percentileUs(cmd, 1.0);
  }
}

BENCHMARK_CAPTURE(BM_ImuToCommandLatency, truth, "truth")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_ImuToCommandLatency, imu, "imu")->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
