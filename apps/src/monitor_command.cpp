#include "aerobat/apps/monitor_command.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "aerobat/apps/json_writer.hpp"
#include "aerobat/apps/topic_meter.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/dds/participant.hpp"
#include "aerobat/dds/reader.hpp"
#include "aerobat/dds/topics.hpp"

namespace aerobat::apps {
namespace {

using dds::TopicId;

std::atomic<bool> g_monitor_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void onMonitorSignal(int) { g_monitor_stop.store(true); }

/// How many events the table shows.
constexpr std::size_t kLatestEvents = 8;

/// One topic's reader, its deadline watcher and its meter.
template <typename T>
struct Sub {
  Sub(const dds::Participant& p, TopicId topic, core::TimeNs t_join_ns)
      : id(topic), reader(p, topic, dds::readerQos(topic)), meter(t_join_ns) {}
  TopicId id;
  dds::Reader<T> reader;
  /// State topics: a second reader requesting the deadline the writer offers (known once a
  /// writer matched), whose requested-deadline-missed status the table shows.
  std::unique_ptr<dds::Reader<T>> watch;
  core::TimeNs deadline_ns = 0;
  TopicMeter meter;
};

struct EventLine {
  double t_s = 0.0;
  std::string kind, task, detail;
  std::uint64_t cycle = 0;
  double value = 0.0;
};

class Monitor {
 public:
  /// Listens on `interface_name`: `lo` by default, like every shipped mission (DESIGN.md §6).
  /// `trace`, when not null, receives one CSV row per sample (see --trace); not owned.
  Monitor(int domain, const std::string& interface_name, std::FILE* trace)
      : trace_(trace),
        participant_(domain, interface_name),
        truth_(participant_, TopicId::kTruth, t_join_ns_),
        estimate_(participant_, TopicId::kEstimate, t_join_ns_),
        control_(participant_, TopicId::kControl, t_join_ns_),
        trajectory_(participant_, TopicId::kTrajectory, t_join_ns_),
        map_(participant_, TopicId::kMap, t_join_ns_),
        frontiers_(participant_, TopicId::kFrontiers, t_join_ns_),
        task_stats_(participant_, TopicId::kTaskStats, t_join_ns_),
        events_(participant_, TopicId::kEvents, t_join_ns_),
        waitset_(dds::check(dds_create_waitset(participant_.handle()), "dds_create_waitset")) {
    forEach([&](auto& s) {
      dds::check(dds_set_status_mask(s.reader.handle(), DDS_DATA_AVAILABLE_STATUS), "dds_set_status_mask");
      dds::check(dds_waitset_attach(waitset_.get(), s.reader.handle(), 0), "dds_waitset_attach");
    });
  }

  /// Receive until CLOCK_MONOTONIC `until_ns` or a stop request.
  void pollUntil(core::TimeNs until_ns) {
    while (!g_monitor_stop.load()) {
      const core::TimeNs now = dds::monotonicNowNs();
      if (now >= until_ns) break;
      const dds_duration_t wait = std::min<core::TimeNs>(until_ns - now, 200 * core::kNsPerMs);
      (void)dds_waitset_wait(waitset_.get(), nullptr, 0, wait);
      takeAll();
      updateWatchers();  // cheap once every state topic has its watcher
    }
    takeAll();
    updateWatchers();
  }

  [[nodiscard]] bool anyReceived() const {
    bool any = false;
    forEach([&](const auto& s) { any |= s.meter.received() > 0; });
    return any;
  }

  void printTable(int domain, double elapsed_s, double window_s, bool whole_run) const;
  [[nodiscard]] std::string json(const char* type, double elapsed_s, double window_s, bool whole_run) const;

  void resetWindows() {
    forEach([](auto& s) { s.meter.resetWindow(); });
  }

 private:
  template <typename F>
  void forEach(F&& f) {
    f(truth_);
    f(estimate_);
    f(control_);
    f(trajectory_);
    f(map_);
    f(frontiers_);
    f(task_stats_);
    f(events_);
  }
  template <typename F>
  void forEach(F&& f) const {
    const_cast<Monitor*>(this)->forEach([&](const auto& s) { f(s); });
  }

  template <typename T, typename F>
  void take(Sub<T>& s, F&& on_sample) {
    (void)s.reader.takeEach([&](const T& m, const dds_sample_info_t&) {
      const core::TimeNs t_recv = dds::monotonicNowNs();
      s.meter.onSample(m.header.seq, m.header.t_publish, t_recv);
      if (trace_ != nullptr) {
        const std::string_view name = dds::topicName(s.id);
        std::fprintf(trace_, "%.*s,%llu,%lld,%lld,%lld\n", static_cast<int>(name.size()), name.data(),
                     static_cast<unsigned long long>(m.header.seq), static_cast<long long>(m.header.t_sample),
                     static_cast<long long>(m.header.t_publish), static_cast<long long>(t_recv));
      }
      on_sample(m);
    });
  }

  void takeAll() {
    take(truth_, [&](const aerobat_msg_VehicleState& m) { last_truth_ = m; });
    take(estimate_, [&](const aerobat_msg_VehicleState& m) { last_estimate_ = m; });
    take(control_, [&](const aerobat_msg_ControlInput& m) { last_control_ = m; });
    take(trajectory_, [&](const aerobat_msg_Trajectory& m) {
      last_plan_seq_ = m.plan_seq;
      last_plan_feasible_ = m.feasible;
      last_plan_knots_ = m.knots._length;
      if (!m.feasible) ++infeasible_plans_;
    });
    take(map_, [&](const aerobat_msg_OccupancyGrid2D& m) {
      map_w_ = m.width;
      map_h_ = m.height;
      map_res_ = m.resolution;
    });
    take(frontiers_, [&](const aerobat_msg_Frontiers& m) { frontier_groups_ = m.groups._length; });
    take(task_stats_, [&](const aerobat_msg_TaskStats& m) {
      tasks_.assign(m.tasks._buffer, m.tasks._buffer + m.tasks._length);
    });
    take(events_, [&](const aerobat_msg_Event& m) {
      EventLine e{core::nsToSeconds(m.t_run), m.kind, m.task, m.detail, m.cycle, m.value};
      ++event_counts_[e.kind];
      ++event_counts_[e.kind + ":" + e.task];
      latest_events_.push_back(std::move(e));
      if (latest_events_.size() > kLatestEvents) latest_events_.pop_front();
    });
  }

  /// Create the deadline watchers of the state topics once their writer's deadline is known.
  void updateWatchers() {
    forEach([&](auto& s) {
      if (!dds::hasDeadline(s.id) || s.watch) return;
      s.deadline_ns = s.reader.offeredDeadlineNs();
      if (s.deadline_ns > 0) {
        using T = std::remove_cvref_t<decltype(s.reader)>;
        s.watch = std::make_unique<T>(participant_, s.id, dds::readerQos(s.id, 1, s.deadline_ns));
      }
    });
  }

  std::FILE* trace_ = nullptr;
  dds::Participant participant_;
  /// When the readers were created: samples published before it reached this monitor as
  /// history (transient-local) and are no latency (see TopicMeter).
  core::TimeNs t_join_ns_ = dds::monotonicNowNs();
  Sub<aerobat_msg_VehicleState> truth_, estimate_;
  Sub<aerobat_msg_ControlInput> control_;
  Sub<aerobat_msg_Trajectory> trajectory_;
  Sub<aerobat_msg_OccupancyGrid2D> map_;
  Sub<aerobat_msg_Frontiers> frontiers_;
  Sub<aerobat_msg_TaskStats> task_stats_;
  Sub<aerobat_msg_Event> events_;
  dds::Entity waitset_;

  aerobat_msg_VehicleState last_truth_{}, last_estimate_{};
  aerobat_msg_ControlInput last_control_{};
  std::uint64_t last_plan_seq_ = 0, infeasible_plans_ = 0;
  bool last_plan_feasible_ = false;
  std::uint32_t last_plan_knots_ = 0, frontier_groups_ = 0;
  int map_w_ = 0, map_h_ = 0;
  double map_res_ = 0.0;
  std::vector<aerobat_msg_TaskStat> tasks_;
  std::map<std::string, std::uint64_t> event_counts_;  // "kind" and "kind:task"
  std::deque<EventLine> latest_events_;
};

double speedOf(const aerobat_msg_VehicleState& s) { return std::sqrt(s.x[10] * s.x[10] + s.x[11] * s.x[11] + s.x[12] * s.x[12]); }

void Monitor::printTable(int domain, double elapsed_s, double window_s, bool whole_run) const {
  if (isatty(STDOUT_FILENO)) std::printf("\033[H\033[2J");
  std::printf("aerobat monitor: domain %d on %s, %.1f s%s\n", domain, participant_.interfaceName().c_str(), elapsed_s,
              whole_run ? " (whole run)" : "");
  std::printf("%-24s %8s %9s %11s %11s %8s %9s\n", "topic", "received", "rate Hz", "lat p50 us", "lat p99 us",
              "dropped", "deadline");
  forEach([&](const auto& s) {
    const auto& m = s.meter;
    std::printf("%-24s %8llu %9.1f %11.1f %11.1f %8llu ", std::string(dds::topicName(s.id)).c_str(),
                static_cast<unsigned long long>(m.received()), whole_run ? m.meanRateHz() : m.windowRateHz(window_s),
                m.latencyUs(0.5, whole_run), m.latencyUs(0.99, whole_run), static_cast<unsigned long long>(m.dropped()));
    if (s.watch) {
      std::printf("%3u missed (%.0f ms)\n", s.watch->requestedDeadlineMissed(), core::nsToSeconds(s.deadline_ns) * 1e3);
    } else {
      std::printf("%9s\n", "-");
    }
  });
  if (!tasks_.empty()) {
    std::printf("\n%-11s %7s %8s %7s %8s %10s %10s %10s %11s\n", "task", "rate Hz", "cycles", "misses", "overruns",
                "exec p50us", "exec p99us", "exec maxus", "jitter p99us");
    for (const auto& t : tasks_) {
      std::printf("%-11s %7.1f %8llu %7llu %8llu %10.1f %10.1f %10.1f %11.1f\n", t.name, t.rate_hz,
                  static_cast<unsigned long long>(t.cycles), static_cast<unsigned long long>(t.deadline_misses),
                  static_cast<unsigned long long>(t.overruns), t.exec_p50_us, t.exec_p99_us, t.exec_max_us,
                  t.jitter_p99_us);
    }
  }
  if (!latest_events_.empty()) {
    std::printf("\nlatest events:\n");
    for (const auto& e : latest_events_) {
      std::printf("  t=%7.2f s  %-16s %-10s cycle %-6llu value %-9.3g %s\n", e.t_s, e.kind.c_str(), e.task.c_str(),
                  static_cast<unsigned long long>(e.cycle), e.value, e.detail.c_str());
    }
  }
  if (truth_.meter.received() > 0) {
    const auto& s = last_truth_;
    std::printf("\nvehicle (truth): pos [%6.2f %6.2f %5.2f] m  speed %5.2f m/s  clearance %5.2f m  goal %6.2f m\n", s.x[0],
                s.x[1], s.x[2], speedOf(s), s.clearance_m, s.goal_distance_m);
  }
  if (estimate_.meter.received() > 0) {
    const auto& s = last_estimate_;
    std::printf("vehicle (estimate): pos [%6.2f %6.2f %5.2f] m  speed %5.2f m/s  goal %6.2f m\n", s.x[0], s.x[1], s.x[2],
                speedOf(s), s.goal_distance_m);
  }
  if (trajectory_.meter.received() > 0) {
    std::printf("plan %llu: %s, %u knots; %llu infeasible so far\n", static_cast<unsigned long long>(last_plan_seq_),
                last_plan_feasible_ ? "feasible" : "infeasible", last_plan_knots_,
                static_cast<unsigned long long>(infeasible_plans_));
  }
  if (map_.meter.received() > 0) {
    std::printf("map %dx%d cells at %.2f m; %u frontiers\n", map_w_, map_h_, map_res_, frontier_groups_);
  }
  std::fflush(stdout);
}

std::string Monitor::json(const char* type, double elapsed_s, double window_s, bool whole_run) const {
  JsonWriter w;
  w.beginObject().field("type", type).field("elapsed_s", elapsed_s);
  w.key("topics").beginObject();
  forEach([&](const auto& s) {
    const auto& m = s.meter;
    w.key(dds::topicName(s.id)).beginObject();
    w.field("received", static_cast<unsigned long long>(m.received()));
    w.field("rate_hz", whole_run ? m.meanRateHz() : m.windowRateHz(window_s));
    w.field("latency_p50_us", m.latencyUs(0.5, whole_run)).field("latency_p99_us", m.latencyUs(0.99, whole_run));
    w.field("latency_max_us", m.latencyUs(1.0, whole_run));
    w.field("dropped", static_cast<unsigned long long>(m.dropped()));
    w.field("out_of_order", static_cast<unsigned long long>(m.outOfOrder()));
    if (s.watch) {
      w.field("deadline_ms", core::nsToSeconds(s.deadline_ns) * 1e3);
      w.field("deadline_missed", static_cast<unsigned long long>(s.watch->requestedDeadlineMissed()));
    }
    w.endObject();
  });
  w.endObject();
  w.key("tasks").beginObject();
  for (const auto& t : tasks_) {
    w.key(t.name).beginObject();
    w.field("rate_hz", t.rate_hz).field("deadline_ms", t.deadline_ms);
    w.field("cycles", static_cast<unsigned long long>(t.cycles));
    w.field("deadline_misses", static_cast<unsigned long long>(t.deadline_misses));
    w.field("overruns", static_cast<unsigned long long>(t.overruns));
    w.field("exec_p50_us", t.exec_p50_us).field("exec_p99_us", t.exec_p99_us).field("exec_max_us", t.exec_max_us);
    w.field("jitter_p99_us", t.jitter_p99_us);
    w.endObject();
  }
  w.endObject();
  w.key("event_counts").beginObject();
  for (const auto& [k, n] : event_counts_) w.field(k, static_cast<unsigned long long>(n));
  w.endObject();
  w.key("latest_events").beginArray();
  for (const auto& e : latest_events_) {
    w.beginObject().field("t_s", e.t_s).field("kind", e.kind).field("task", e.task);
    w.field("cycle", static_cast<unsigned long long>(e.cycle)).field("value", e.value).field("detail", e.detail);
    w.endObject();
  }
  w.endArray();
  if (truth_.meter.received() > 0) {
    const auto& s = last_truth_;
    w.key("vehicle").beginObject();
    w.key("position").beginArray().value(s.x[0]).value(s.x[1]).value(s.x[2]).endArray();
    w.field("speed_mps", speedOf(s)).field("clearance_m", s.clearance_m).field("goal_distance_m", s.goal_distance_m);
    w.endObject();
  }
  w.endObject();
  return w.str();
}

}  // namespace

int monitorCommand(const MonitorArgs& args) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> trace(nullptr, &std::fclose);
  if (!args.trace_path.empty()) {
    trace.reset(std::fopen(args.trace_path.c_str(), "w"));
    if (!trace) throw core::ConfigError("--trace: cannot write '" + args.trace_path + "': " + std::strerror(errno));
    std::fprintf(trace.get(), "topic,seq,t_sample_ns,t_publish_ns,t_receive_ns\n");
  }
  Monitor mon(static_cast<int>(args.domain), args.interface, trace.get());
  g_monitor_stop.store(false);
  struct sigaction sa {}, old_int {}, old_term {};
  sa.sa_handler = onMonitorSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  const core::TimeNs t0 = dds::monotonicNowNs();
  const double duration_s = args.duration_s > 0.0 ? args.duration_s : (args.once ? 2.0 : 0.0);
  const core::TimeNs t_end = duration_s > 0.0 ? t0 + core::secondsToNs(duration_s) : core::TimeNs{INT64_MAX};
  core::TimeNs t_window = t0;
  while (!g_monitor_stop.load() && dds::monotonicNowNs() < t_end) {
    const core::TimeNs next = args.once ? t_end : std::min(t_end, t_window + core::kNsPerSec);
    mon.pollUntil(next);
    const core::TimeNs now = dds::monotonicNowNs();
    if (!args.once) {
      const double window_s = core::nsToSeconds(now - t_window);
      const double elapsed_s = core::nsToSeconds(now - t0);
      if (args.json) {
        std::printf("%s\n", mon.json("refresh", elapsed_s, window_s, false).c_str());
        std::fflush(stdout);
      } else {
        mon.printTable(static_cast<int>(args.domain), elapsed_s, window_s, false);
      }
      mon.resetWindows();
    }
    t_window = now;
  }
  const double elapsed_s = core::nsToSeconds(dds::monotonicNowNs() - t0);
  if (args.json) {
    std::printf("%s\n", mon.json("summary", elapsed_s, elapsed_s, true).c_str());
  } else {
    mon.printTable(static_cast<int>(args.domain), elapsed_s, elapsed_s, true);
  }
  std::fflush(stdout);
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (!mon.anyReceived()) {
    std::fprintf(stderr, "aerobat monitor: nothing received on domain %ld\n", args.domain);
    return 1;
  }
  return 0;
}

}  // namespace aerobat::apps
