#pragma once
/// \file foxglove_protocol.hpp
/// The framing of the Foxglove WebSocket protocol, subprotocol `foxglove.websocket.v1`
/// (https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md), as far as `aerobat
/// foxglove` speaks it: the server's serverInfo, advertise and status text messages, its binary
/// Message Data frames, and the client's subscribe / unsubscribe requests. Plain functions over
/// strings, no sockets: the server (foxglove_server.hpp) sends and receives what they make and
/// read, and tests check them byte for byte.
///
/// Threads: any (no shared state).

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace aerobat::apps::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

/// One channel as advertised: the channel table's entry with its wire id.
struct AdvertisedChannel {
  std::uint32_t id = 0;
  std::string_view topic;
  std::string_view schema_name;
  std::string_view schema;  ///< JSON Schema text
};

/// {"op":"serverInfo", "name", "capabilities": [], "metadata", "sessionId"}.
[[nodiscard]] std::string serverInfoMessage(std::string_view name,
                                            std::span<const std::pair<std::string, std::string>> metadata,
                                            std::string_view session_id);
/// {"op":"advertise","channels":[{id, topic, encoding "json", schemaName, schema, schemaEncoding "jsonschema"}]}.
[[nodiscard]] std::string advertiseMessage(std::span<const AdvertisedChannel> channels);
/// {"op":"status","level":0|1|2,"message":...} (0 info, 1 warning, 2 error).
[[nodiscard]] std::string statusMessage(int level, std::string_view message);

/// Bytes of a Message Data frame's header: opcode 0x01, uint32 subscription id, uint64
/// timestamp ns, both little endian.
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;
/// The whole Message Data frame: header, then `payload`.
[[nodiscard]] std::string messageDataFrame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                                           std::string_view payload);

/// A client's subscribe request: (subscription id, channel id) pairs.
struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;
};
/// A client's unsubscribe request: subscription ids.
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
/// Any other op this server does not support (its name), or a malformed message (`error` set).
struct OtherOp {
  std::string op;
  std::string error;
};
using ClientOp = std::variant<Subscribe, Unsubscribe, OtherOp>;

/// Reads one text message of a client. Never throws: malformed JSON, a missing op or a field
/// of the wrong type gives OtherOp with `error` saying what was wrong.
[[nodiscard]] ClientOp parseClientMessage(std::string_view text);

}  // namespace aerobat::apps::foxglove
