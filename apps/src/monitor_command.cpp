#include "aerobat/apps/monitor_command.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "aerobat/apps/monitor_view.hpp"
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

/// One topic's reader and its deadline watcher.
template <typename T>
struct Sub {
  Sub(const dds::Participant& p, TopicId topic) : id(topic), reader(p, topic, dds::readerQos(topic)) {}
  TopicId id;
  dds::Reader<T> reader;
  /// State topics: a second reader requesting the deadline the writer offers (known once a
  /// writer matched), whose requested-deadline-missed status the table shows.
  std::unique_ptr<dds::Reader<T>> watch;
  core::TimeNs deadline_ns = 0;
};

/// The readers of every topic; what they receive goes to a MonitorView.
class Monitor {
 public:
  /// Listens on `interface_name`: `lo` by default, like every shipped mission (DESIGN.md §6).
  /// `trace`, when not null, receives one CSV row per sample (see --trace); not owned.
  Monitor(int domain, const std::string& interface_name, std::FILE* trace)
      : trace_(trace),
        participant_(domain, interface_name),
        truth_(participant_, TopicId::kTruth),
        estimate_(participant_, TopicId::kEstimate),
        control_(participant_, TopicId::kControl),
        trajectory_(participant_, TopicId::kTrajectory),
        map_(participant_, TopicId::kMap),
        frontiers_(participant_, TopicId::kFrontiers),
        task_stats_(participant_, TopicId::kTaskStats),
        events_(participant_, TopicId::kEvents),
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

  [[nodiscard]] bool anyReceived() const { return view_.anyReceived(); }

  void printTable(int domain, double elapsed_s, double window_s, bool whole_run) {
    if (isatty(STDOUT_FILENO)) std::printf("\033[H\033[2J");
    showWatches();
    view_.printTable(stdout, domain, participant_.interfaceName(), elapsed_s, window_s, whole_run);
  }
  [[nodiscard]] std::string json(const char* type, double elapsed_s, double window_s, bool whole_run) {
    showWatches();
    return view_.json(type, elapsed_s, window_s, whole_run);
  }

  void resetWindows() { view_.resetWindows(); }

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

  template <typename T>
  void take(Sub<T>& s) {
    (void)s.reader.takeEach([&](const T& m, const dds_sample_info_t&) {
      const core::TimeNs t_recv = dds::monotonicNowNs();
      if (trace_ != nullptr) {
        const std::string_view name = dds::topicName(s.id);
        std::fprintf(trace_, "%.*s,%llu,%lld,%lld,%lld\n", static_cast<int>(name.size()), name.data(),
                     static_cast<unsigned long long>(m.header.seq), static_cast<long long>(m.header.t_sample),
                     static_cast<long long>(m.header.t_publish), static_cast<long long>(t_recv));
      }
      view_.onSample(s.id, m, t_recv);
    });
  }

  void takeAll() {
    forEach([&](auto& s) { take(s); });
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

  /// The watchers' deadline misses so far, into the view.
  void showWatches() {
    forEach([&](auto& s) {
      if (s.watch) view_.setDeadlineWatch(s.id, s.deadline_ns, s.watch->requestedDeadlineMissed());
    });
  }

  std::FILE* trace_ = nullptr;
  dds::Participant participant_;
  /// When the readers were created: samples published before it reached this monitor as
  /// history (transient-local) and are no latency (see TopicMeter).
  core::TimeNs t_join_ns_ = dds::monotonicNowNs();
  MonitorView view_{t_join_ns_};
  Sub<aerobat_msg_VehicleState> truth_, estimate_;
  Sub<aerobat_msg_ControlInput> control_;
  Sub<aerobat_msg_Trajectory> trajectory_;
  Sub<aerobat_msg_OccupancyGrid2D> map_;
  Sub<aerobat_msg_Frontiers> frontiers_;
  Sub<aerobat_msg_TaskStats> task_stats_;
  Sub<aerobat_msg_Event> events_;
  dds::Entity waitset_;
};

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
