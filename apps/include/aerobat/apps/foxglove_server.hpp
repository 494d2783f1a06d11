#pragma once
/// \file foxglove_server.hpp
/// A Foxglove WebSocket server (subprotocol foxglove.websocket.v1, foxglove_protocol.hpp) on
/// Boost.Beast: it accepts clients on one address (127.0.0.1 for `aerobat foxglove`), greets
/// each with serverInfo and one advertise of every channel, keeps each client's subscriptions
/// and sends it the messages of the channels it subscribed as Message Data frames.
///
/// (libwebsocketpp-dev 0.8.2, Debian's, does not compile as C++20 with GCC 12: its logger
/// declares constructors with template-ids. Boost.Beast, from libboost-dev, does.)
///
/// A slow client never blocks the publisher: each client has a send queue, and a message that
/// would take the queue past Options::max_queued_bytes is dropped for that client and counted.
///
/// Threads: the server runs its own network thread (all socket work and all per-client state
/// live there). Construct and destroy on one thread; publish(), subscribed() and stats() from
/// any thread.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "aerobat/apps/foxglove_protocol.hpp"

namespace aerobat::apps::foxglove {

class FoxgloveServer {
 public:
  struct Options {
    std::string address = "127.0.0.1";  ///< never another by default (issue #21)
    std::uint16_t port = 8765;          ///< 0: any free port (port() tells which)
    std::string name = "aerobat";       ///< serverInfo name
    std::vector<std::pair<std::string, std::string>> metadata = {};  ///< serverInfo metadata
    std::size_t max_queued_bytes = std::size_t{32} << 20;       ///< per client
  };
  /// One channel to advertise (owned copies of the table's strings).
  struct Channel {
    std::uint32_t id = 0;
    std::string topic, schema_name, schema;
  };
  /// One message for every subscriber of `channel_id`.
  struct Message {
    std::uint32_t channel_id = 0;
    std::uint64_t timestamp_ns = 0;
    std::string payload;  ///< JSON text
  };
  struct Stats {
    std::uint64_t clients_connected = 0;  ///< so far
    std::uint64_t clients_now = 0;
    std::uint64_t frames_sent = 0;        ///< Message Data frames queued to a client
    std::uint64_t frames_dropped = 0;     ///< refused by a full client queue
  };

  /// Binds `options.address:port` and starts the network thread. Throws std::runtime_error
  /// naming the address and port when it cannot listen (e.g. the port is taken).
  FoxgloveServer(Options options, std::vector<Channel> channels);
  /// Closes every client (a close frame) and stops the network thread.
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// The port listened on.
  [[nodiscard]] std::uint16_t port() const noexcept;
  /// Any thread: whether some client subscribes channel `channel_id` now (callers skip
  /// encoding what nobody reads).
  [[nodiscard]] bool subscribed(std::uint32_t channel_id) const noexcept;
  /// Any thread: hands `batch` to the network thread, which sends each message to the
  /// channel's subscribers.
  void publish(std::vector<Message> batch);
  [[nodiscard]] Stats stats() const noexcept;

 private:
  friend class Session;  // one client's connection (foxglove_server.cpp)
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aerobat::apps::foxglove
