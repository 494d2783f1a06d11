// FoxgloveServer with a Boost.Beast WebSocket client on 127.0.0.1 (port 0: any free port):
// subprotocol, greeting, subscriptions, Message Data frames, status replies, the close.
#include "aerobat/apps/foxglove_server.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace aerobat::apps::foxglove {
namespace {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

std::vector<FoxgloveServer::Channel> twoChannels() {
  return {{1, "/a", "test.A", R"({"type":"object"})"}, {2, "/b", "test.B", R"({"type":"object"})"}};
}

/// A blocking client.
class Client {
 public:
  explicit Client(std::uint16_t port, bool offer_subprotocol = true) : ws_(io_) {
    tcp::resolver resolver(io_);
    net::connect(ws_.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    ws_.set_option(websocket::stream_base::decorator([offer_subprotocol](websocket::request_type& req) {
      if (offer_subprotocol) req.set(beast::http::field::sec_websocket_protocol, "x.other, foxglove.websocket.v1");
    }));
    ws_.handshake(response_, "127.0.0.1", "/");
  }
  [[nodiscard]] std::string subprotocol() const {
    return std::string(response_[beast::http::field::sec_websocket_protocol]);
  }
  /// The next message and whether it was binary.
  std::pair<std::string, bool> next() {
    beast::flat_buffer b;
    ws_.read(b);
    return {beast::buffers_to_string(b.data()), ws_.got_binary()};
  }
  json nextJson() {
    auto [text, binary] = next();
    EXPECT_FALSE(binary);
    return json::parse(text);
  }
  void send(const std::string& text) {
    ws_.text(true);
    ws_.write(net::buffer(text));
  }
  websocket::stream<tcp::socket>& ws() { return ws_; }

 private:
  net::io_context io_;
  websocket::stream<tcp::socket> ws_;
  websocket::response_type response_;
};

/// Publish on `channel` until the server has seen `n` subscribers of it (the subscribe
/// message is read on the server's thread): a bounded count of polls, no clock.
bool waitSubscribed(const FoxgloveServer& s, std::uint32_t channel, bool want = true) {
  for (int i = 0; i < 100'000; ++i) {
    if (s.subscribed(channel) == want) return true;
    std::this_thread::yield();
  }
  return false;
}

TEST(FoxgloveServer, GreetsWithServerInfoThenAdvertiseAndSelectsTheSubprotocol) {
  FoxgloveServer server({.port = 0, .metadata = {{"k", "v"}}}, twoChannels());
  ASSERT_NE(server.port(), 0);
  Client c(server.port());
  EXPECT_EQ(c.subprotocol(), "foxglove.websocket.v1");
  const json info = c.nextJson();
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["metadata"]["k"], "v");
  const json adv = c.nextJson();
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 2u);
  EXPECT_EQ(adv["channels"][1]["topic"], "/b");
  EXPECT_EQ(adv["channels"][1]["schemaEncoding"], "jsonschema");
}

TEST(FoxgloveServer, SendsOnlySubscribedChannelsAsMessageDataWithTheClientsSubscriptionId) {
  FoxgloveServer server({.port = 0}, twoChannels());
  Client c(server.port());
  (void)c.nextJson();
  (void)c.nextJson();
  c.send(R"({"op":"subscribe","subscriptions":[{"id":42,"channelId":2}]})");
  ASSERT_TRUE(waitSubscribed(server, 2));
  EXPECT_FALSE(server.subscribed(1));
  server.publish({{1, 5, R"({"not":"wanted"})"}, {2, 0x0102030405ull, R"({"x":1})"}});
  const auto [frame, binary] = c.next();
  EXPECT_TRUE(binary);
  ASSERT_EQ(frame.size(), kMessageDataHeaderBytes + 7);
  EXPECT_EQ(frame, messageDataFrame(42, 0x0102030405ull, R"({"x":1})"));

  c.send(R"({"op":"unsubscribe","subscriptionIds":[42]})");
  ASSERT_TRUE(waitSubscribed(server, 2, false));
  const auto st = server.stats();
  EXPECT_EQ(st.frames_sent, 1u);
  EXPECT_EQ(st.clients_now, 1u);
}

TEST(FoxgloveServer, AnswersBadRequestsWithAStatusAndKeepsTheConnection) {
  FoxgloveServer server({.port = 0}, twoChannels());
  Client c(server.port());
  (void)c.nextJson();
  (void)c.nextJson();
  c.send(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":9}]})");
  json st = c.nextJson();
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 2);
  EXPECT_EQ(st["message"], "no channel 9");
  c.send("{not json");
  st = c.nextJson();
  EXPECT_EQ(st["level"], 1);
  c.send(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":1,"channelId":2}]})");
  st = c.nextJson();
  EXPECT_EQ(st["message"], "subscription id 1 is in use");
  EXPECT_TRUE(server.subscribed(1));
  EXPECT_FALSE(server.subscribed(2));
}

TEST(FoxgloveServer, AClientWithoutTheSubprotocolIsServedWithoutOne) {
  FoxgloveServer server({.port = 0}, twoChannels());
  Client c(server.port(), false);
  EXPECT_EQ(c.subprotocol(), "");
  EXPECT_EQ(c.nextJson()["op"], "serverInfo");
}

TEST(FoxgloveServer, StoppingClosesEveryClientWithGoingAway) {
  auto server = std::make_unique<FoxgloveServer>(FoxgloveServer::Options{.port = 0}, twoChannels());
  Client c(server->port());
  (void)c.nextJson();
  (void)c.nextJson();
  std::thread stopper([&] { server.reset(); });
  beast::flat_buffer b;
  beast::error_code ec;
  c.ws().read(b, ec);  // the close frame: answered by Beast, then the read ends
  EXPECT_EQ(ec, websocket::error::closed);
  EXPECT_EQ(c.ws().reason().code, websocket::close_code::going_away);
  stopper.join();
}

TEST(FoxgloveServer, ATakenPortIsANamedError) {
  FoxgloveServer first({.port = 0}, twoChannels());
  try {
    FoxgloveServer second({.port = first.port()}, twoChannels());
    FAIL() << "a second server listened on the same port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(first.port())),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace aerobat::apps::foxglove
