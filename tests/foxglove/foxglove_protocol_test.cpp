// The Foxglove WebSocket protocol's framing as aerobat foxglove writes and reads it
// (foxglove_protocol.hpp), against the spec's tables (docs/spec.md of foxglove/ws-protocol).
#include "aerobat/apps/foxglove_protocol.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aerobat/apps/cli.hpp"
#include "aerobat/core/config.hpp"

namespace aerobat::apps::foxglove {
namespace {

using nlohmann::json;

TEST(FoxgloveProtocol, MessageDataIsOpcodeSubscriptionTimestampLittleEndianThenPayload) {
  const std::string f = messageDataFrame(0x01020304u, 0x1122334455667788ull, R"({"a":1})");
  ASSERT_EQ(f.size(), kMessageDataHeaderBytes + 7);
  const auto byte = [&](std::size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(f[i])); };
  EXPECT_EQ(byte(0), 0x01u);
  EXPECT_EQ(byte(1), 0x04u);  // uint32 LE
  EXPECT_EQ(byte(4), 0x01u);
  EXPECT_EQ(byte(5), 0x88u);  // uint64 LE
  EXPECT_EQ(byte(12), 0x11u);
  EXPECT_EQ(f.substr(13), R"({"a":1})");
}

TEST(FoxgloveProtocol, AdvertiseNamesEveryChannelWithJsonEncodingAndJsonSchema) {
  const AdvertisedChannel chans[] = {{1, "/tf", "foxglove.FrameTransform", R"({"type":"object"})"},
                                     {2, "/aerobat/map", "foxglove.Grid", "{}"}};
  const json j = json::parse(advertiseMessage(chans));
  EXPECT_EQ(j["op"], "advertise");
  ASSERT_EQ(j["channels"].size(), 2u);
  EXPECT_EQ(j["channels"][0]["id"], 1);
  EXPECT_EQ(j["channels"][0]["topic"], "/tf");
  EXPECT_EQ(j["channels"][0]["encoding"], "json");
  EXPECT_EQ(j["channels"][0]["schemaName"], "foxglove.FrameTransform");
  EXPECT_EQ(j["channels"][0]["schema"], R"({"type":"object"})");
  EXPECT_EQ(j["channels"][0]["schemaEncoding"], "jsonschema");
  EXPECT_EQ(j["channels"][1]["id"], 2);
}

TEST(FoxgloveProtocol, ServerInfoAndStatus) {
  const std::pair<std::string, std::string> meta[] = {{"dds_domain", "3"}};
  const json info = json::parse(serverInfoMessage("aerobat", meta, "42"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "aerobat");
  EXPECT_TRUE(info["capabilities"].is_array());
  EXPECT_TRUE(info["capabilities"].empty());
  EXPECT_EQ(info["metadata"]["dds_domain"], "3");
  EXPECT_EQ(info["sessionId"], "42");
  const json st = json::parse(statusMessage(1, "no such op"));
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 1);
  EXPECT_EQ(st["message"], "no such op");
}

TEST(FoxgloveProtocol, ReadsSubscribeAndUnsubscribe) {
  const ClientOp s = parseClientMessage(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":1}]})");
  ASSERT_TRUE(std::holds_alternative<Subscribe>(s));
  const auto& subs = std::get<Subscribe>(s).subscriptions;
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[0], (std::pair<std::uint32_t, std::uint32_t>{0, 3}));
  EXPECT_EQ(subs[1], (std::pair<std::uint32_t, std::uint32_t>{7, 1}));
  const ClientOp u = parseClientMessage(R"({"op":"unsubscribe","subscriptionIds":[7, 0]})");
  ASSERT_TRUE(std::holds_alternative<Unsubscribe>(u));
  EXPECT_EQ(std::get<Unsubscribe>(u).subscription_ids, (std::vector<std::uint32_t>{7, 0}));
}

TEST(FoxgloveProtocol, MalformedOrUnsupportedMessagesAreNamedNotThrown) {
  for (const char* bad : {"", "not json", "[1,2]", R"({"subscriptions":[]})", R"({"op":3})",
                          R"({"op":"subscribe"})", R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4294967296}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
                          R"({"op":"unsubscribe","subscriptionIds":["a"]})"}) {
    const ClientOp op = parseClientMessage(bad);
    ASSERT_TRUE(std::holds_alternative<OtherOp>(op)) << bad;
    EXPECT_FALSE(std::get<OtherOp>(op).error.empty()) << bad;
  }
  const ClientOp other = parseClientMessage(R"({"op":"getParameters","parameterNames":[]})");
  ASSERT_TRUE(std::holds_alternative<OtherOp>(other));
  EXPECT_EQ(std::get<OtherOp>(other).op, "getParameters");
  EXPECT_TRUE(std::get<OtherOp>(other).error.empty());
}

std::string errorOf(const std::vector<std::string>& args) {
  try {
    (void)parseFoxgloveArgs(args);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FoxgloveArgs, DefaultsAndFlags) {
  const FoxgloveArgs d = parseFoxgloveArgs({});
  EXPECT_EQ(d.port, 8765);
  EXPECT_EQ(d.domain, 0);
  EXPECT_EQ(d.interface, "lo");
  EXPECT_EQ(d.duration_s, 0.0);
  const FoxgloveArgs a = parseFoxgloveArgs({"--port", "9000", "--domain", "7", "--interface", "eth0", "--duration", "2.5"});
  EXPECT_EQ(a.port, 9000);
  EXPECT_EQ(a.domain, 7);
  EXPECT_EQ(a.interface, "eth0");
  EXPECT_DOUBLE_EQ(a.duration_s, 2.5);
  const char* argv[] = {"aerobat", "foxglove", "--port", "0"};
  EXPECT_EQ(std::get<FoxgloveArgs>(parseCommandLine(4, argv)).port, 0);
}

TEST(FoxgloveArgs, BadArgumentsAreOneLineErrors) {
  EXPECT_EQ(errorOf({"--port", "70000"}), "--port: 70000 is out of range (allowed: 0 to 65535)");
  EXPECT_EQ(errorOf({"--port"}), "--port: missing value");
  EXPECT_EQ(errorOf({"--domain", "x"}), "--domain: 'x' is not an integer");
  EXPECT_EQ(errorOf({"--bind", "0.0.0.0"}), "foxglove: unknown argument '--bind' (see aerobat --help)");
  EXPECT_NE(errorOf({"--interface", "lo\"/>"}).find("is not an interface name"), std::string::npos);
  EXPECT_NE(errorOf({"--duration", "0"}).find("--duration: '0' is not allowed"), std::string::npos);
  EXPECT_NE(errorOf({"--duration", "nan"}).find("--duration: 'nan' is not allowed"), std::string::npos);
}

}  // namespace
}  // namespace aerobat::apps::foxglove
