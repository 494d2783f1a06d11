#include "aerobat/apps/run_command.hpp"

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>

#include "aerobat/apps/flight_recorder.hpp"
#include "aerobat/apps/mcap_sink.hpp"
#include "aerobat/apps/problem_log.hpp"
#include "aerobat/apps/run_header.hpp"
#include "aerobat/apps/stack.hpp"
#include "aerobat/apps/text_files_sink.hpp"
#include "aerobat/core/stats.hpp"
#include "aerobat/core/wall_clock.hpp"
#include "aerobat/middleware/clock.hpp"
#include "aerobat/middleware/make_executor.hpp"

#include <opencv2/core/utility.hpp>

namespace aerobat::apps {
namespace {

std::atomic<middleware::Executor*> g_executor{nullptr};
std::atomic<int> g_signal{0};  ///< the first signal that stopped the run; 0: none
static_assert(std::atomic<middleware::Executor*>::is_always_lock_free);
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void onSignal(int sig) {
  int none = 0;
  (void)g_signal.compare_exchange_strong(none, sig);
  if (auto* e = g_executor.load()) e->requestStop();
}

/// The signals that stop a run (and write its outputs): Ctrl-C, kill, a closed terminal,
/// Ctrl-backslash.
constexpr std::array<int, 4> kStopSignals{SIGINT, SIGTERM, SIGHUP, SIGQUIT};

/// kStopSignals ask the executor to stop for as long as this object lives.
class SignalGuard {
 public:
  explicit SignalGuard(middleware::Executor& e) {
    g_signal.store(0);
    g_executor.store(&e);
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    for (std::size_t i = 0; i < kStopSignals.size(); ++i) sigaction(kStopSignals[i], &sa, &old_[i]);
  }
  ~SignalGuard() {
    for (std::size_t i = 0; i < kStopSignals.size(); ++i) sigaction(kStopSignals[i], &old_[i], nullptr);
    g_executor.store(nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  std::array<struct sigaction, kStopSignals.size()> old_{};
};

/// The `aborted` event of a run stopped by `sig` at run time `t_ns`.
core::Event abortedEvent(int sig, core::TimeNs t_ns) {
  core::Event e;
  e.t_ns = t_ns;
  e.kind = core::EventKind::kAborted;
  e.setTask("run");
  e.value = sig;
  const char* name = sigabbrev_np(sig);
  e.setDetail(std::string("stopped by SIG") + (name ? name : std::to_string(sig).c_str()));
  return e;
}

/// The DDS bridge for this run, or null with the reason in `status` (DESIGN.md §6: a stack
/// without DDS still flies and says so once).
std::unique_ptr<DdsBridge> startDds(const Mission& mission, const RunArgs& args, std::string& status, bool& failed) {
  failed = false;
  if (args.no_dds) {
    status = "off (--no-dds)";
    return nullptr;
  }
  if (!mission.dds.enabled) {
    status = "off (dds.enabled: false)";
    return nullptr;
  }
  try {
    auto bridge = std::make_unique<DdsBridge>(mission);
    status = "on, " + bridge->describe();
    return bridge;
  } catch (const std::exception& e) {
    status = std::string("unavailable (") + e.what() + "); flying without it";
    failed = true;
    return nullptr;
  }
}

TimingHistogram histogramOf(const middleware::LatencyHistogram& h) {
  TimingHistogram out;
  for (std::size_t i = 0; i < middleware::LatencyHistogram::kBucketCount; ++i) {
    const auto n = h.bucketCount(i);
    if (n == 0) continue;
    const auto lo = middleware::LatencyHistogram::bucketLowNs(i);
    out.push_back({core::nsToUs(lo), core::nsToUs(lo + middleware::LatencyHistogram::bucketWidthNs(i)), n});
  }
  return out;
}

}  // namespace

RunSummary flyMission(const Mission& mission_file, const RunArgs& args, FlightLog* log_out, FlightRecorder* recorder) {
  // --inject faults join the mission's own `faults`.
  std::optional<Mission> with_faults;
  if (!args.faults.empty()) {
    with_faults.emplace(mission_file);
    with_faults->faults.insert(with_faults->faults.end(), args.faults.begin(), args.faults.end());
  }
  const Mission& mission = with_faults ? *with_faults : mission_file;
  // The planner's wall-clock caps run on this clock in real time. Virtual time passes none:
  // caps would make results depend on the machine's load; iteration caps alone end the
  // solves, so one seed gives bit-identical runs.
  // With --exec-time measured the caps count the planning thread's CPU time, as the executor
  // counts its execution time.
  const middleware::MonotonicClock wall_clock;
  const middleware::ThreadCpuClock cpu_clock;
  const core::WallClock* planning_budget = nullptr;
  if (args.clock == core::ClockKind::kRealtime) {
    planning_budget = &wall_clock;
  } else if (args.exec_time_measured) {
    planning_budget = &cpu_clock;
  }
  // OpenCV's parallel_for_ pool (KLT in the estimator's front end, StereoBM in mapping) would
  // spread each call over worker threads the runtime does not own: unpinned, not SCHED_FIFO,
  // landing on the core of the 100 Hz loop. Image work runs sequentially in the calling task's
  // thread instead (process-wide; bench_estimation measures both settings).
  cv::setNumThreads(0);
  auto executor = middleware::makeExecutor(
      core::name(args.clock), {},
      args.exec_time_measured ? middleware::ExecTime::kMeasured : middleware::ExecTime::kInjected);
  std::string dds_status;
  bool dds_failed = false;
  auto dds = startDds(mission, args, dds_status, dds_failed);
  const std::unique_ptr<Stack> stack =
      buildStack(mission, StackEnv{.executor = *executor,
                                   .request_stop = [&executor] { executor->requestStop(); },
                                   .dds = std::move(dds),
                                   .quiet = args.quiet,
                                   .planning_budget = planning_budget,
                                   .recorder = recorder,
                                   .record_problems = !args.record_problems.empty(),
                                   .snapshot_field = args.clock == core::ClockKind::kLockstep && !args.exec_time_measured
                                                         ? mapping::FieldBuild::kOnFirstUse
                                                         : mapping::FieldBuild::kNow});
  TelemetryTask& telemetry = *stack->telemetry;
  if (dds_failed) {
    core::Event e;
    e.kind = core::EventKind::kDdsUnavailable;
    e.setTask("telemetry");
    e.setDetail(dds_status);
    telemetry.addEvent(e);
  }
  if (!args.quiet) {
    std::printf("  DDS: %s\n", dds_status.c_str());
    std::printf("flying (%s clock)...\n", std::string(core::name(args.clock)).c_str());
    std::fflush(stdout);
  } else if (dds_failed) {
    std::fprintf(stderr, "aerobat: DDS %s\n", dds_status.c_str());
  }
  // Tie order in lockstep = add order: the sim samples the world first, telemetry drains last.
  for (middleware::Task* task : stack->tasks()) executor->add(*task);
  for (const auto& inj : args.injections) {
    executor->injectOverrun(inj.task, static_cast<std::uint64_t>(inj.every),
                            static_cast<core::TimeNs>(inj.extra_ms * static_cast<double>(core::kNsPerMs)));
  }
  // sim_stall acts where the real one would: in the sim task's step (the sim reports it).
  for (const auto& f : mission.faults) {
    if (f.kind == core::FaultKind::kSimStall) executor->injectStall("sim", f.at_ns, f.delay_ns);
  }
  executor->setStartedCallback([&](const middleware::Executor& e) {
    if (args.quiet) return;
    for (const auto& line : e.setupReport()) std::printf("  %s\n", line.c_str());
    std::fflush(stdout);
  });

  {
    SignalGuard guard(*executor);
    // Backstop: the sim ends the flight at the time limit; the executor a little later.
    executor->run(core::secondsToNs(mission.time_limit_s + 1.0));
  }

  const SimTask& sim = *stack->sim;
  const int sig = g_signal.load();
  if (sig != 0) {
    telemetry.addEvent(abortedEvent(sig, core::secondsToNs(sim.flightTimeS())));
    telemetry.handOver();
  }
  RunSummary s;
  s.stop_signal = sig;
  s.mission = mission.name;
  s.seed = mission.seed;
  s.clock = args.clock;
  s.exec_time_measured = args.exec_time_measured;
  Outcome o = sim.outcome();
  if (o == Outcome::kRunning) o = sig != 0 ? Outcome::kAborted : Outcome::kTimeout;
  s.outcome = o;
  s.success = o == Outcome::kReached;
  s.goal_distance_m = (sim.state().segment<3>(core::sx::kPos) - mission.goal.position_W).norm();
  s.flight_time_s = sim.flightTimeS();
  s.min_clearance_m = sim.minClearanceM();
  s.collision_p_W = sim.collisionPoint();
  s.tasks = executor->snapshots();
  for (std::size_t i = 0; i < executor->taskCount(); ++i) s.histograms.push_back(histogramOf(executor->stats(i).execTime()));
  s.setup_report = executor->setupReport();
  s.estimator = mission.estimator;
  s.divergences = stack->estimation->divergences();
  s.frames_dropped = stack->channels->frames_to_estimation.q.rejectedPushes();
  s.dds_active = telemetry.ddsActive();
  summariseLog(telemetry.log(), s);
  if (mission.map == core::MapMode::kObserved) {
    const MappingTask& mapping = *stack->mapping;
    s.observed_map = true;
    s.map_updates = static_cast<long long>(mapping.updateTimesMs().size());
    s.map_update_p50_ms = core::percentile(mapping.updateTimesMs(), 0.5);
    s.map_update_p99_ms = core::percentile(mapping.updateTimesMs(), 0.99);
    telemetry.log().observed_tree = mapping.observedTree();
  }
  if (log_out) *log_out = std::move(telemetry.log());
  return s;
}

namespace {
McapSinkOptions mcapSinkOptions(const Mission& mission, const RunHeader& header) {
  McapSinkOptions o;
  o.compression = *mcap::parseCompression(mission.flight_log.compression);  // validated on load
  o.map_hz = mission.flight_log.map_hz;
  o.goal_W = mission.goal.position_W;
  o.map_z_m = mission.start.position_W.z();
  o.run_metadata = {{"mission", header.mission},
                    {"seed", std::to_string(header.seed)},
                    {"clock", std::string(core::name(header.clock))},
                    {"estimator", std::string(core::name(header.estimator))},
                    {"map", std::string(core::name(header.map))},
                    {"sensor", std::string(core::name(mission.sensor))}};
  return o;
}

/// `--print-wiring`: the stack this mission would fly, built but never run.
void printWiring(const Mission& mission, const RunArgs& args) {
  auto executor = middleware::makeExecutor(core::name(args.clock));
  const std::unique_ptr<Stack> stack =
      buildStack(mission, StackEnv{.executor = *executor, .request_stop = [] {}, .dds = nullptr, .quiet = true});
  const bool mermaid = args.print_wiring == RunArgs::PrintWiring::kMermaid;
  std::fputs((mermaid ? stack->wiring.mermaid() : stack->wiring.text()).c_str(), stdout);
}
}  // namespace

int runCommand(const RunArgs& args) {
  const Mission mission = loadMission(args.mission, args.sets, args.seed);
  for (const auto& inj : args.injections) {
    bool known = false;
    for (const auto& n : kTaskNames) known |= n == inj.task;
    if (!known) {
      throw core::ConfigError("--inject: unknown task '" + inj.task + "' (allowed: " + core::joinWords(kTaskNames) + ")");
    }
  }
  for (const auto& f : args.faults) {
    if (core::nsToSeconds(f.at_ns) >= mission.time_limit_s) {
      std::ostringstream os;
      os << "--inject '" << f.text() << "': at is not before the mission's time limit (" << mission.time_limit_s
         << " s)";
      throw core::ConfigError(os.str());
    }
  }
  if (args.print_wiring != RunArgs::PrintWiring::kNone) {
    printWiring(mission, args);
    return 0;
  }
  if (!args.out_dir.empty()) prepareOutputDir(args.out_dir);  // before anything flies
  if (!args.quiet) {
    std::printf("%s", mission.describe().c_str());
    std::fflush(stdout);
  }
  // The flight recorder writes run.json now and the streamed files while the run flies.
  std::unique_ptr<FlightRecorder> recorder;
  if (!args.out_dir.empty() || !args.record_problems.empty()) {
    std::vector<std::unique_ptr<RecordSink>> sinks;
    if (!args.out_dir.empty()) {
      const RunHeader header = runHeaderOf(mission, args);
      writeRunHeader(args.out_dir, header);
      sinks.push_back(std::make_unique<TextFilesSink>(args.out_dir));
      if (mission.flight_log.mcap) {
        sinks.push_back(std::make_unique<McapSink>(std::filesystem::path(args.out_dir) / "flight.mcap",
                                                   mcapSinkOptions(mission, header)));
      }
    }
    if (!args.record_problems.empty()) {
      try {
        sinks.push_back(std::make_unique<ProblemLogSink>(args.record_problems, args.mission, args.sets, mission.seed));
      } catch (const std::exception& e) {
        throw core::ConfigError(std::string("--record-problems: ") + e.what());
      }
    }
    recorder = std::make_unique<FlightRecorder>(std::move(sinks));
  }
  FlightLog log;
  const RunSummary s = flyMission(mission, args, &log, recorder.get());
  if (recorder) {
    std::string failures;
    try {
      recorder->close();
    } catch (const std::exception& e) {
      failures = e.what();
    }
    try {
      if (!args.out_dir.empty()) writeRunOutputs(args.out_dir, mission, log, s);
    } catch (const std::exception& e) {
      failures += (failures.empty() ? "" : "; ") + std::string(e.what());
    }
    if (!failures.empty()) throw std::runtime_error(failures);
  }
  if (!args.quiet) {
    printSummaryTable(s);
    if (!args.out_dir.empty()) std::printf("outputs in %s\n", args.out_dir.c_str());
  }
  // Stopped by a signal: 128 + its number, as a shell reports a process the signal killed.
  return s.stop_signal != 0 ? 128 + s.stop_signal : 0;
}

}  // namespace aerobat::apps
