#pragma once
/// \file foxglove_command.hpp
/// `aerobat foxglove [--domain N] [--interface NAME] [--port P] [--duration S]`: the live view
/// (issue #21). A separate process, like `aerobat monitor`, that subscribes to every aerobat
/// DDS topic (DdsSubscriber; Cyclone DDS on `--interface`, `lo` by default) and serves what it
/// receives over the Foxglove WebSocket protocol on ws://127.0.0.1:P (8765 by default; never
/// another address): the channels of foxglove_messages.hpp, with Foxglove's well-known schemas
/// (FoxgloveBridge says which topic feeds which channel). The flight never waits for it: DDS
/// decouples the two processes, a slow client only loses its own messages, and the process
/// lowers its own CPU priority (nice +10) so the flight's telemetry task goes first.
///
/// Stops on Ctrl-C / SIGTERM (or after `--duration S`), closing every client, and prints what
/// it served. Exit code 0; 1 when it cannot listen on the port or DDS cannot start.
///
/// Threads: the DDS loop on the calling thread, the WebSocket server on its own.

#include "aerobat/apps/cli.hpp"

namespace aerobat::apps {

/// The whole command; returns the process exit code. Throws std::runtime_error when the port
/// cannot be listened on, dds::DdsError when DDS cannot start.
int foxgloveCommand(const FoxgloveArgs& args);

}  // namespace aerobat::apps
