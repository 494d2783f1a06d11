#include "aerobat/apps/foxglove_protocol.hpp"

#include <limits>

#include <nlohmann/json.hpp>

namespace aerobat::apps::foxglove {

namespace {

using Json = nlohmann::ordered_json;

/// A JSON number that is an integer in [0, 2^32).
bool isUint32(const Json& j) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>() <= std::numeric_limits<std::uint32_t>::max();
  if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    return v >= 0 && v <= static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max());
  }
  return false;
}

OtherOp malformed(std::string op, std::string what) { return OtherOp{std::move(op), std::move(what)}; }

ClientOp parseSubscribe(const Json& j) {
  const auto it = j.find("subscriptions");
  if (it == j.end() || !it->is_array()) return malformed("subscribe", "subscribe: 'subscriptions' must be an array");
  Subscribe s;
  for (const auto& e : *it) {
    if (!e.is_object() || !e.contains("id") || !e.contains("channelId") || !isUint32(e["id"]) ||
        !isUint32(e["channelId"])) {
      return malformed("subscribe", "subscribe: each subscription needs integer 'id' and 'channelId'");
    }
    s.subscriptions.emplace_back(e["id"].get<std::uint32_t>(), e["channelId"].get<std::uint32_t>());
  }
  return s;
}

ClientOp parseUnsubscribe(const Json& j) {
  const auto it = j.find("subscriptionIds");
  if (it == j.end() || !it->is_array()) {
    return malformed("unsubscribe", "unsubscribe: 'subscriptionIds' must be an array");
  }
  Unsubscribe u;
  for (const auto& e : *it) {
    if (!isUint32(e)) return malformed("unsubscribe", "unsubscribe: subscription ids must be integers");
    u.subscription_ids.push_back(e.get<std::uint32_t>());
  }
  return u;
}

}  // namespace

std::string serverInfoMessage(std::string_view name, std::span<const std::pair<std::string, std::string>> metadata,
                              std::string_view session_id) {
  Json meta = Json::object();
  for (const auto& [k, v] : metadata) meta[k] = v;
  const Json j{{"op", "serverInfo"},
               {"name", name},
               {"capabilities", Json::array()},
               {"metadata", std::move(meta)},
               {"sessionId", session_id}};
  return j.dump();
}

std::string advertiseMessage(std::span<const AdvertisedChannel> channels) {
  Json list = Json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "jsonschema"}});
  }
  const Json j{{"op", "advertise"}, {"channels", std::move(list)}};
  return j.dump();
}

std::string statusMessage(int level, std::string_view message) {
  const Json j{{"op", "status"}, {"level", level}, {"message", message}};
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string messageDataFrame(std::uint32_t subscription_id, std::uint64_t timestamp_ns, std::string_view payload) {
  std::string frame(kMessageDataHeaderBytes + payload.size(), '\0');
  frame[0] = static_cast<char>(0x01);
  for (int i = 0; i < 4; ++i) frame[1 + i] = static_cast<char>((subscription_id >> (8 * i)) & 0xffu);
  for (int i = 0; i < 8; ++i) frame[5 + i] = static_cast<char>((timestamp_ns >> (8 * i)) & 0xffu);
  frame.replace(kMessageDataHeaderBytes, payload.size(), payload);
  return frame;
}

ClientOp parseClientMessage(std::string_view text) {
  const Json j = Json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return malformed("", "the message is not JSON");
  if (!j.is_object()) return malformed("", "the message is not a JSON object");
  const auto op = j.find("op");
  if (op == j.end() || !op->is_string()) return malformed("", "the message has no string 'op'");
  const std::string name = op->get<std::string>();
  if (name == "subscribe") return parseSubscribe(j);
  if (name == "unsubscribe") return parseUnsubscribe(j);
  return OtherOp{name, ""};
}

}  // namespace aerobat::apps::foxglove
