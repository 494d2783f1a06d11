// DDS loopback: a publisher process (this test binary re-executed in peer mode) and a
// subscriber (the test) exchange every topic type of DESIGN.md §6 over Cyclone DDS pinned to
// `lo`. Content must round-trip exactly; deliberate seq gaps must be counted by the monitor's
// TopicMeter. Unique domain per run (from the pid) so parallel tests never cross-talk.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "aerobat/apps/topic_meter.hpp"
#include "aerobat/dds/participant.hpp"
#include "aerobat/dds/reader.hpp"
#include "aerobat/dds/topics.hpp"
#include "aerobat/dds/writer.hpp"

extern char** environ;

namespace aerobat::dds {
namespace {

constexpr std::uint64_t kSamples = 20;
constexpr const char* kPeerEnv = "AEROBAT_DDS_PEER_DOMAIN";

/// Seqs the publisher skips on purpose, per topic (a reliable and a best-effort one).
bool skipped(TopicId id, std::uint64_t seq) {
  if (id == TopicId::kEvents) return seq == 5;
  if (id == TopicId::kTruth) return seq == 11 || seq == 12;
  return false;
}
std::uint64_t gapOf(TopicId id) {
  std::uint64_t n = 0;
  for (std::uint64_t s = 1; s <= kSamples; ++s) n += skipped(id, s) ? 1 : 0;
  return n;
}

aerobat_msg_Header headerOf(std::uint64_t seq) { return {static_cast<std::int64_t>(seq) * 1'000'003, 0, seq}; }
double val(std::uint64_t seq, int i) { return 0.1 * static_cast<double>(seq) + std::sqrt(2.0) * i; }

// ---- deterministic content of sample `seq` of each type (sequences backed by Storage) ----
struct Storage {
  std::vector<aerobat_msg_Knot> knots;
  std::vector<std::uint8_t> cells;
  std::vector<aerobat_msg_Frontier> groups;
  std::vector<std::vector<aerobat_msg_GridCell>> group_cells;
  std::vector<aerobat_msg_TaskStat> tasks;
};
template <typename Seq, typename V>
void pointAt(Seq& s, V& v) {
  s._buffer = v.data();
  s._length = s._maximum = static_cast<std::uint32_t>(v.size());
  s._release = false;
}

aerobat_msg_VehicleState makeState(std::uint64_t seq) {
  aerobat_msg_VehicleState m{};
  m.header = headerOf(seq);
  for (int i = 0; i < 16; ++i) m.x[i] = val(seq, i);
  for (int i = 0; i < 9; ++i) m.cov_diag[i] = val(seq, 100 + i);
  m.valid = seq % 2 == 0;
  m.clearance_m = val(seq, 200);
  m.goal_distance_m = val(seq, 201);
  return m;
}
aerobat_msg_ControlInput makeControl(std::uint64_t seq) {
  aerobat_msg_ControlInput m{};
  m.header = headerOf(seq);
  for (int i = 0; i < 4; ++i) m.u[i] = val(seq, i);
  m.policy_seq = seq * 7;
  m.holding = seq % 3 == 0;
  return m;
}
aerobat_msg_Trajectory makeTrajectory(std::uint64_t seq, Storage& st) {
  aerobat_msg_Trajectory m{};
  m.header = headerOf(seq);
  m.plan_seq = seq + 100;
  m.t_start = static_cast<std::int64_t>(seq) * 5;
  m.h = val(seq, 1);
  m.feasible = seq % 4 != 0;
  m.solve_ms = val(seq, 2);
  m.cycle_ms = val(seq, 3);
  st.knots.resize(10 + seq);
  for (std::size_t k = 0; k < st.knots.size(); ++k) {
    for (int i = 0; i < 16; ++i) st.knots[k].x[i] = val(seq, static_cast<int>(k) * 20 + i);
    for (int i = 0; i < 4; ++i) st.knots[k].u[i] = -val(seq, static_cast<int>(k) * 20 + i);
  }
  pointAt(m.knots, st.knots);
  return m;
}
aerobat_msg_OccupancyGrid2D makeMap(std::uint64_t seq, Storage& st) {
  aerobat_msg_OccupancyGrid2D m{};
  m.header = headerOf(seq);
  m.map_seq = seq;
  // The last sample has the hallway's full size (520 x 380: fragmented on the wire).
  m.width = seq == kSamples ? 520 : 40 + static_cast<int>(seq);
  m.height = seq == kSamples ? 380 : 30;
  m.resolution = 0.1;
  m.origin_x = val(seq, 1);
  m.origin_y = val(seq, 2);
  st.cells.resize(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height));
  for (std::size_t i = 0; i < st.cells.size(); ++i) st.cells[i] = static_cast<std::uint8_t>((i * 7 + seq) % 3);
  pointAt(m.cells, st.cells);
  return m;
}
aerobat_msg_Frontiers makeFrontiers(std::uint64_t seq, Storage& st) {
  aerobat_msg_Frontiers m{};
  m.header = headerOf(seq);
  m.map_seq = seq;
  const std::size_t n = seq % 4;
  st.groups.resize(n);
  st.group_cells.resize(n);
  for (std::size_t g = 0; g < n; ++g) {
    st.groups[g].mean_x = val(seq, static_cast<int>(g));
    st.groups[g].mean_y = -val(seq, static_cast<int>(g));
    st.groups[g].nearest_to_mean = {static_cast<std::int32_t>(g), static_cast<std::int32_t>(seq)};
    st.group_cells[g].resize(3 + g);
    for (std::size_t c = 0; c < st.group_cells[g].size(); ++c) {
      st.group_cells[g][c] = {static_cast<std::int32_t>(c), static_cast<std::int32_t>(g * 10 + seq)};
    }
    pointAt(st.groups[g].cells, st.group_cells[g]);
  }
  pointAt(m.groups, st.groups);
  return m;
}
aerobat_msg_TaskStats makeTaskStats(std::uint64_t seq, Storage& st) {
  aerobat_msg_TaskStats m{};
  m.header = headerOf(seq);
  const char* names[] = {"sim", "estimation", "mapping", "planning", "control", "monitor", "telemetry"};
  st.tasks.resize(7);
  for (std::size_t i = 0; i < 7; ++i) {
    auto& t = st.tasks[i];
    t = {};
    std::strncpy(t.name, names[i], sizeof(t.name) - 1);
    t.rate_hz = val(seq, static_cast<int>(i));
    t.deadline_ms = val(seq, 10 + static_cast<int>(i));
    t.cycles = seq * 100 + i;
    t.deadline_misses = seq + i;
    t.overruns = i;
    t.exec_p50_us = val(seq, 20);
    t.exec_p99_us = val(seq, 21);
    t.exec_max_us = val(seq, 22);
    t.jitter_p99_us = val(seq, 23);
  }
  pointAt(m.tasks, st.tasks);
  return m;
}
aerobat_msg_Event makeEvent(std::uint64_t seq) {
  aerobat_msg_Event m{};
  m.header = headerOf(seq);
  m.t_run = static_cast<std::int64_t>(seq) * 11;
  std::strncpy(m.kind, "deadline_miss", sizeof(m.kind) - 1);
  std::strncpy(m.task, "planning", sizeof(m.task) - 1);
  m.cycle = seq * 5;
  m.exec_ns = static_cast<std::int64_t>(seq) * 300'000'000;
  m.deadline_ns = 200'000'000;
  m.value = val(seq, 0);
  const std::string d = "injected overrun #" + std::to_string(seq) + " with a detail long enough to matter";
  std::strncpy(m.detail, d.c_str(), sizeof(m.detail) - 1);
  return m;
}

// ---- exact comparison ----
void expectHeader(const aerobat_msg_Header& got, std::uint64_t seq) {
  EXPECT_EQ(got.t_sample, headerOf(seq).t_sample);
  EXPECT_EQ(got.seq, seq);
  EXPECT_GT(got.t_publish, 0);
}
template <typename T>
void expectArray(const T* a, const T* b, std::size_t n, const char* what) {
  EXPECT_EQ(0, std::memcmp(a, b, n * sizeof(T))) << what;
}
void expectEqual(const aerobat_msg_VehicleState& g, const aerobat_msg_VehicleState& e) {
  expectArray(g.x, e.x, 16, "x");
  expectArray(g.cov_diag, e.cov_diag, 9, "cov_diag");
  EXPECT_EQ(g.valid, e.valid);
  EXPECT_EQ(g.clearance_m, e.clearance_m);
  EXPECT_EQ(g.goal_distance_m, e.goal_distance_m);
}
void expectEqual(const aerobat_msg_ControlInput& g, const aerobat_msg_ControlInput& e) {
  expectArray(g.u, e.u, 4, "u");
  EXPECT_EQ(g.policy_seq, e.policy_seq);
  EXPECT_EQ(g.holding, e.holding);
}
void expectEqual(const aerobat_msg_Trajectory& g, const aerobat_msg_Trajectory& e) {
  EXPECT_EQ(g.plan_seq, e.plan_seq);
  EXPECT_EQ(g.t_start, e.t_start);
  EXPECT_EQ(g.h, e.h);
  EXPECT_EQ(g.feasible, e.feasible);
  EXPECT_EQ(g.solve_ms, e.solve_ms);
  EXPECT_EQ(g.cycle_ms, e.cycle_ms);
  ASSERT_EQ(g.knots._length, e.knots._length);
  expectArray(g.knots._buffer, e.knots._buffer, e.knots._length, "knots");
}
void expectEqual(const aerobat_msg_OccupancyGrid2D& g, const aerobat_msg_OccupancyGrid2D& e) {
  EXPECT_EQ(g.map_seq, e.map_seq);
  EXPECT_EQ(g.width, e.width);
  EXPECT_EQ(g.height, e.height);
  EXPECT_EQ(g.resolution, e.resolution);
  EXPECT_EQ(g.origin_x, e.origin_x);
  EXPECT_EQ(g.origin_y, e.origin_y);
  ASSERT_EQ(g.cells._length, e.cells._length);
  expectArray(g.cells._buffer, e.cells._buffer, e.cells._length, "cells");
}
void expectEqual(const aerobat_msg_Frontiers& g, const aerobat_msg_Frontiers& e) {
  EXPECT_EQ(g.map_seq, e.map_seq);
  ASSERT_EQ(g.groups._length, e.groups._length);
  for (std::uint32_t i = 0; i < e.groups._length; ++i) {
    const auto &a = g.groups._buffer[i], &b = e.groups._buffer[i];
    EXPECT_EQ(a.mean_x, b.mean_x);
    EXPECT_EQ(a.mean_y, b.mean_y);
    EXPECT_EQ(a.nearest_to_mean.col, b.nearest_to_mean.col);
    EXPECT_EQ(a.nearest_to_mean.row, b.nearest_to_mean.row);
    ASSERT_EQ(a.cells._length, b.cells._length);
    expectArray(a.cells._buffer, b.cells._buffer, b.cells._length, "frontier cells");
  }
}
void expectEqual(const aerobat_msg_TaskStats& g, const aerobat_msg_TaskStats& e) {
  ASSERT_EQ(g.tasks._length, e.tasks._length);
  for (std::uint32_t i = 0; i < e.tasks._length; ++i) {
    const auto &a = g.tasks._buffer[i], &b = e.tasks._buffer[i];
    EXPECT_STREQ(a.name, b.name);
    EXPECT_EQ(a.rate_hz, b.rate_hz);
    EXPECT_EQ(a.deadline_ms, b.deadline_ms);
    EXPECT_EQ(a.cycles, b.cycles);
    EXPECT_EQ(a.deadline_misses, b.deadline_misses);
    EXPECT_EQ(a.overruns, b.overruns);
    EXPECT_EQ(a.exec_p50_us, b.exec_p50_us);
    EXPECT_EQ(a.exec_p99_us, b.exec_p99_us);
    EXPECT_EQ(a.exec_max_us, b.exec_max_us);
    EXPECT_EQ(a.jitter_p99_us, b.jitter_p99_us);
  }
}
void expectEqual(const aerobat_msg_Event& g, const aerobat_msg_Event& e) {
  EXPECT_EQ(g.t_run, e.t_run);
  EXPECT_STREQ(g.kind, e.kind);
  EXPECT_STREQ(g.task, e.task);
  EXPECT_EQ(g.cycle, e.cycle);
  EXPECT_EQ(g.exec_ns, e.exec_ns);
  EXPECT_EQ(g.deadline_ns, e.deadline_ns);
  EXPECT_EQ(g.value, e.value);
  EXPECT_STREQ(g.detail, e.detail);
}

int testDomain() { return 1 + static_cast<int>(getpid() % 200); }

// ---- the publisher (peer mode: this binary, re-executed with kPeerEnv set) ----
template <typename T>
struct Pub {
  Pub(const Participant& p, TopicId id, core::TimeNs deadline_ns = 0) : id(id), w(p, id, writerQos(id, deadline_ns)) {}
  TopicId id;
  Writer<T> w;
};

template <typename T, typename Make>
void publishOne(Pub<T>& p, std::uint64_t seq, Make&& make) {
  if (skipped(p.id, seq)) return;
  Storage st;
  T m = make(seq, st);
  m.header.t_publish = monotonicNowNs();
  ASSERT_TRUE(p.w.write(m));
}

TEST(DdsLoopbackPeer, PublishesEveryTopic) {
  const char* env = std::getenv(kPeerEnv);
  if (!env) GTEST_SKIP() << "publisher side of DdsLoopback.EveryTopicRoundTrips (runs only as its child)";
  Participant part(std::atoi(env), "lo");
  Pub<aerobat_msg_VehicleState> truth(part, TopicId::kTruth, 100 * core::kNsPerMs), est(part, TopicId::kEstimate, 100 * core::kNsPerMs);
  Pub<aerobat_msg_ControlInput> control(part, TopicId::kControl);
  Pub<aerobat_msg_Trajectory> traj(part, TopicId::kTrajectory);
  Pub<aerobat_msg_OccupancyGrid2D> map(part, TopicId::kMap);
  Pub<aerobat_msg_Frontiers> fr(part, TopicId::kFrontiers);
  Pub<aerobat_msg_TaskStats> stats(part, TopicId::kTaskStats);
  Pub<aerobat_msg_Event> events(part, TopicId::kEvents);
  // Wait (generously) until the subscriber matched every writer.
  for (int i = 0; i < 600; ++i) {
    const bool all = truth.w.matchedReaders() && est.w.matchedReaders() && control.w.matchedReaders() &&
                     traj.w.matchedReaders() && map.w.matchedReaders() && fr.w.matchedReaders() &&
                     stats.w.matchedReaders() && events.w.matchedReaders();
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  auto plain = [](auto make) { return [make](std::uint64_t s, Storage&) { return make(s); }; };
  for (std::uint64_t seq = 1; seq <= kSamples; ++seq) {
    publishOne(truth, seq, plain(makeState));
    publishOne(est, seq, plain(makeState));
    publishOne(control, seq, plain(makeControl));
    publishOne(traj, seq, makeTrajectory);
    publishOne(map, seq, makeMap);
    publishOne(fr, seq, makeFrontiers);
    publishOne(stats, seq, makeTaskStats);
    publishOne(events, seq, plain(makeEvent));
    // Keep-last-1 reliable writers: give each sample time to be acknowledged.
    for (auto h : {traj.w.handle(), map.w.handle(), fr.w.handle(), stats.w.handle(), events.w.handle()}) {
      (void)dds_wait_for_acks(h, DDS_SECS(5));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
}

// ---- the subscriber ----
template <typename T>
struct Sub {
  Sub(const Participant& p, TopicId id) : id(id), r(p, id, readerQos(id)) {}
  TopicId id;
  Reader<T> r;
  apps::TopicMeter meter;
  int mismatches = 0;
};

template <typename T, typename Make>
void takeAndCheck(Sub<T>& s, Make&& make) {
  (void)s.r.takeEach([&](const T& got, const dds_sample_info_t&) {
    s.meter.onSample(got.header.seq, got.header.t_publish, monotonicNowNs());
    Storage st;
    const T expected = make(got.header.seq, st);
    const bool failed_before = ::testing::Test::HasFailure();
    expectHeader(got.header, got.header.seq);
    expectEqual(got, expected);
    if (!failed_before && ::testing::Test::HasFailure()) ++s.mismatches;
  });
}

pid_t spawnPublisher(int domain) {
  const std::string env_kv = std::string(kPeerEnv) + "=" + std::to_string(domain);
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e) envp.push_back(*e);
  envp.push_back(const_cast<char*>(env_kv.c_str()));
  envp.push_back(nullptr);
  char filter[] = "--gtest_filter=DdsLoopbackPeer.PublishesEveryTopic";
  char exe[] = "/proc/self/exe";
  char* argv[] = {exe, filter, nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv, envp.data()) != 0) return -1;
  return pid;
}

TEST(DdsLoopback, EveryTopicRoundTripsAndGapsAreCounted) {
  const int domain = testDomain();
  Participant part(domain, "lo");
  Sub<aerobat_msg_VehicleState> truth(part, TopicId::kTruth), est(part, TopicId::kEstimate);
  Sub<aerobat_msg_ControlInput> control(part, TopicId::kControl);
  Sub<aerobat_msg_Trajectory> traj(part, TopicId::kTrajectory);
  Sub<aerobat_msg_OccupancyGrid2D> map(part, TopicId::kMap);
  Sub<aerobat_msg_Frontiers> fr(part, TopicId::kFrontiers);
  Sub<aerobat_msg_TaskStats> stats(part, TopicId::kTaskStats);
  Sub<aerobat_msg_Event> events(part, TopicId::kEvents);

  const pid_t child = spawnPublisher(domain);
  ASSERT_GT(child, 0);
  auto plain = [](auto make) { return [make](std::uint64_t s, Storage&) { return make(s); }; };
  int status = 0;
  bool exited = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto after_exit = give_up;
  while (std::chrono::steady_clock::now() < std::min(give_up, after_exit)) {
    takeAndCheck(truth, plain(makeState));
    takeAndCheck(est, plain(makeState));
    takeAndCheck(control, plain(makeControl));
    takeAndCheck(traj, makeTrajectory);
    takeAndCheck(map, makeMap);
    takeAndCheck(fr, makeFrontiers);
    takeAndCheck(stats, makeTaskStats);
    takeAndCheck(events, plain(makeEvent));
    if (!exited && waitpid(child, &status, WNOHANG) == child) {
      exited = true;
      after_exit = std::chrono::steady_clock::now() + std::chrono::seconds(1);  // drain what is in flight
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!exited) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
    FAIL() << "publisher did not finish";
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "publisher failed, status " << status;

  // Reliable topics: every sample but the skipped ones arrives, and the gap is counted exactly.
  auto expectReliable = [](const auto& s) {
    SCOPED_TRACE(std::string(topicName(s.id)));
    EXPECT_EQ(s.mismatches, 0);
    EXPECT_EQ(s.meter.received(), kSamples - gapOf(s.id));
    EXPECT_EQ(s.meter.dropped(), gapOf(s.id));
    EXPECT_EQ(s.meter.lastSeq(), kSamples);
  };
  expectReliable(traj);
  expectReliable(map);
  expectReliable(fr);
  expectReliable(stats);
  expectReliable(events);
  // Best effort on loopback: losses are possible under load, so bound instead of equate.
  auto expectBestEffort = [](const auto& s) {
    SCOPED_TRACE(std::string(topicName(s.id)));
    EXPECT_EQ(s.mismatches, 0);
    EXPECT_GE(s.meter.received(), (kSamples - gapOf(s.id)) * 8 / 10);
    EXPECT_GE(s.meter.dropped(), gapOf(s.id));
    EXPECT_LE(s.meter.received() + s.meter.dropped(), kSamples);
    EXPECT_EQ(s.meter.outOfOrder(), 0u);
  };
  expectBestEffort(truth);
  expectBestEffort(est);
  expectBestEffort(control);
}

TEST(DdsParticipant, UnknownInterfaceThrows) {
  EXPECT_THROW(Participant(testDomain(), "no-such-if0"), DdsError);
}

TEST(DdsParticipant, ConfigPinsTheInterface) {
  const std::string xml = cycloneConfigXml("lo");
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos) << xml;
}

}  // namespace
}  // namespace aerobat::dds
