#pragma once
/// \file monitor_command.hpp
/// `aerobat monitor [--domain N] [--duration S] [--once] [--json] [--trace FILE]`: the external
/// tool of the design card (DESIGN.md §5–§6). A separate process that subscribes to every
/// aerobat topic on the domain (Cyclone DDS on the loopback interface) and, once a second, shows
/// per topic the rate, the publish->receive latency p50/p99 (from t_publish), samples dropped
/// (seq gaps) and the DDS requested-deadline-missed count (state topics, against the deadline
/// the writer offers); per task statistics (aerobat/task_stats); the latest events; the vehicle
/// state and its distance to the goal.
///
/// - `--duration S`: stop after S seconds (default: until Ctrl-C).
/// - `--once`: print one table (or one JSON line) at the end of the window — --duration S, or
///   2 s — and exit.
/// - `--json`: one JSON object per line: {"type":"refresh",...} each second, and
///   {"type":"summary",...} with whole-run figures at exit.
/// - `--trace FILE`: also write one CSV row per received sample, `topic,seq,t_sample_ns,
///   t_publish_ns,t_receive_ns` (CLOCK_MONOTONIC of this host; t_sample is the run's epoch + the
///   sample's run time, so the truth sample of seq 1 gives the epoch), to find when in a run the
///   latency tail happens (docs/realtime.md, where the state topic's latency tail comes from).
///   The file is opened before DDS starts; failure is an error.
/// Exit code 0 when at least one sample was received, 1 when nothing was.
///
/// Threads: runs on the calling thread (one DDS waitset loop); Cyclone's own threads receive.

#include "aerobat/apps/cli.hpp"

namespace aerobat::apps {

/// The whole command; returns the process exit code. Throws dds::DdsError when DDS cannot start.
int monitorCommand(const MonitorArgs& args);

}  // namespace aerobat::apps
