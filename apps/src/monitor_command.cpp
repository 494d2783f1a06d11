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

#include "aerobat/apps/dds_subscriber.hpp"
#include "aerobat/apps/monitor_view.hpp"
#include "aerobat/core/config.hpp"
#include "aerobat/dds/topics.hpp"

namespace aerobat::apps {
namespace {

using dds::TopicId;

std::atomic<bool> g_monitor_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void onMonitorSignal(int) { g_monitor_stop.store(true); }

/// The readers of every topic; what they receive goes to a MonitorView.
class Monitor {
 public:
  /// Listens on `interface_name`: `lo` by default, like every shipped mission (DESIGN.md §6).
  /// `trace`, when not null, receives one CSV row per sample (see --trace); not owned.
  Monitor(int domain, const std::string& interface_name, std::FILE* trace)
      : trace_(trace), sub_(domain, interface_name) {}

  /// Receive until CLOCK_MONOTONIC `until_ns` or a stop request.
  void pollUntil(core::TimeNs until_ns) {
    while (!g_monitor_stop.load()) {
      const core::TimeNs now = dds::monotonicNowNs();
      if (now >= until_ns) break;
      const dds_duration_t wait = std::min<core::TimeNs>(until_ns - now, 200 * core::kNsPerMs);
      sub_.wait(wait);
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
    view_.printTable(stdout, domain, sub_.participant().interfaceName(), elapsed_s, window_s, whole_run);
  }
  [[nodiscard]] std::string json(const char* type, double elapsed_s, double window_s, bool whole_run) {
    showWatches();
    return view_.json(type, elapsed_s, window_s, whole_run);
  }

  void resetWindows() { view_.resetWindows(); }

 private:
  template <typename F>
  void forEach(F&& f) {
    sub_.forEach(std::forward<F>(f));
  }

  void takeAll() {
    sub_.takeAll([&](TopicId id, const auto& m, core::TimeNs t_recv) {
      if (trace_ != nullptr) {
        const std::string_view name = dds::topicName(id);
        std::fprintf(trace_, "%.*s,%llu,%lld,%lld,%lld\n", static_cast<int>(name.size()), name.data(),
                     static_cast<unsigned long long>(m.header.seq), static_cast<long long>(m.header.t_sample),
                     static_cast<long long>(m.header.t_publish), static_cast<long long>(t_recv));
      }
      view_.onSample(id, m, t_recv);
    });
  }

  /// Create the deadline watchers of the state topics once their writer's deadline is known.
  void updateWatchers() {
    forEach([&](auto& s) {
      if (!dds::hasDeadline(s.id) || s.watch) return;
      s.deadline_ns = s.reader.offeredDeadlineNs();
      if (s.deadline_ns > 0) {
        using T = std::remove_cvref_t<decltype(s.reader)>;
        s.watch = std::make_unique<T>(sub_.participant(), s.id, dds::readerQos(s.id, 1, s.deadline_ns));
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
  /// When the readers were created: samples published before it reached this monitor as
  /// history (transient-local) and are no latency (see TopicMeter).
  core::TimeNs t_join_ns_ = dds::monotonicNowNs();
  DdsSubscriber sub_;
  MonitorView view_{t_join_ns_};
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
