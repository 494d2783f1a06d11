#pragma once
/// \file run_command.hpp
/// `aerobat run`: load and validate the mission, wire the stack's tasks to channels on the
/// chosen executor, fly, write the outputs.

#include "aerobat/apps/cli.hpp"
#include "aerobat/apps/run_outputs.hpp"

namespace aerobat::apps {

/// Fly `mission` (already loaded) once. Installs SIGINT/SIGTERM handlers for the duration.
[[nodiscard]] RunSummary flyMission(const Mission& mission, const RunArgs& args, FlightLog* log_out = nullptr);

/// The whole command; returns the process exit code. Throws core::ConfigError for bad input
/// (before any thread starts).
int runCommand(const RunArgs& args);

}  // namespace aerobat::apps
