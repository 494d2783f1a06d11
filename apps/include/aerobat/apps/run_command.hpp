#pragma once
/// \file run_command.hpp
/// `aerobat run`: load and validate the mission, wire the stack's tasks to channels on the
/// chosen executor, fly, write the outputs.

#include "aerobat/apps/cli.hpp"
#include "aerobat/apps/flight_recorder.hpp"
#include "aerobat/apps/run_outputs.hpp"

namespace aerobat::apps {

/// Fly `mission` (already loaded) once. Installs SIGINT/SIGTERM/SIGHUP/SIGQUIT handlers for
/// the duration: each stops the flight, which then ends with an `aborted` event and outcome
/// aborted (RunSummary::stop_signal names it). `recorder` (may be null) gets the logs while
/// the run flies; the caller closes it.
[[nodiscard]] RunSummary flyMission(const Mission& mission, const RunArgs& args, FlightLog* log_out = nullptr,
                                    FlightRecorder* recorder = nullptr);

/// The whole command; returns the process exit code: 0, or 128 + the signal that stopped the
/// run (after its outputs are written). Throws core::ConfigError for bad input (before any
/// thread starts).
int runCommand(const RunArgs& args);

}  // namespace aerobat::apps
