#include "aerobat/apps/foxglove_command.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <string>

#include "aerobat/apps/dds_subscriber.hpp"
#include "aerobat/apps/foxglove_bridge.hpp"
#include "aerobat/apps/foxglove_server.hpp"

namespace aerobat::apps {

namespace {

std::atomic<bool> g_foxglove_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void onFoxgloveSignal(int) { g_foxglove_stop.store(true); }

/// How long the DDS loop waits at most: the map's throttle and the stop flag are looked at
/// this often.
constexpr core::TimeNs kMaxWaitNs = 50 * core::kNsPerMs;

}  // namespace

int foxgloveCommand(const FoxgloveArgs& args) {
  using foxglove::Channel;
  // A viewer yields to the flight: nice +10 (capped at 19 by the kernel), so that on a shared
  // machine the flight's non-real-time telemetry task, which feeds DDS, runs first.
  errno = 0;
  if (nice(10) == -1 && errno != 0) std::fprintf(stderr, "aerobat foxglove: nice(10) failed, running at the caller's priority\n");
  using foxglove::FoxgloveServer;
  const int domain = static_cast<int>(args.domain);
  FoxgloveServer server(
      {.address = "127.0.0.1",
       .port = static_cast<std::uint16_t>(args.port),
       .name = "aerobat",
       .metadata = {{"dds_domain", std::to_string(domain)}, {"dds_interface", args.interface}}},
      foxglove::serverChannels());
  DdsSubscriber sub(domain, args.interface);
  foxglove::FoxgloveBridge bridge({}, [&](Channel c) { return server.subscribed(foxglove::channelId(c)); });

  g_foxglove_stop.store(false);
  struct sigaction sa {}, old_int {}, old_term {};
  sa.sa_handler = onFoxgloveSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  std::printf("aerobat foxglove: ws://127.0.0.1:%u, %zu channels, from DDS domain %d on %s "
              "(Foxglove: Open connection -> Foxglove WebSocket)\n",
              static_cast<unsigned>(server.port()), foxglove::channels().size(), domain, args.interface.c_str());
  std::fflush(stdout);

  std::uint64_t samples = 0;
  const core::TimeNs t0 = dds::monotonicNowNs();
  const core::TimeNs t_end = args.duration_s > 0.0 ? t0 + core::secondsToNs(args.duration_s) : INT64_MAX;
  while (!g_foxglove_stop.load()) {
    const core::TimeNs now = dds::monotonicNowNs();
    if (now >= t_end) break;
    sub.wait(std::min(kMaxWaitNs, t_end - now));
    sub.takeAll([&](dds::TopicId id, const auto& m, core::TimeNs t_recv) {
      ++samples;
      bridge.onSample(id, m, t_recv);
    });
    bridge.flush(dds::monotonicNowNs());
    server.publish(bridge.take());
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);

  const FoxgloveServer::Stats s = server.stats();
  std::uint64_t made = 0;
  for (const auto& c : foxglove::channels()) made += bridge.made(c.channel);
  std::printf("aerobat foxglove: %llu DDS samples (%llu state samples decimated, %llu skipped), %llu messages made, "
              "%llu frames sent to %llu client(s), %llu dropped for slow clients\n",
              static_cast<unsigned long long>(samples), static_cast<unsigned long long>(bridge.decimated()),
              static_cast<unsigned long long>(bridge.skipped()), static_cast<unsigned long long>(made),
              static_cast<unsigned long long>(s.frames_sent), static_cast<unsigned long long>(s.clients_connected),
              static_cast<unsigned long long>(s.frames_dropped));
  std::fflush(stdout);
  return 0;
}

}  // namespace aerobat::apps
