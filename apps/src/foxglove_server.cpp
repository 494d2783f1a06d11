#include "aerobat/apps/foxglove_server.hpp"

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace aerobat::apps::foxglove {

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

/// Whether the client's Sec-WebSocket-Protocol list offers `wanted`.
bool offers(std::string_view header, std::string_view wanted) {
  while (!header.empty()) {
    const std::size_t comma = header.find(',');
    std::string_view item = header.substr(0, comma);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    if (item == wanted) return true;
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace

class Session;

struct FoxgloveServer::Impl {
  Impl(Options options, std::vector<Channel> channel_list);

  void accept();
  void onClosed(const std::shared_ptr<Session>& s);
  void shutdown();
  [[nodiscard]] bool validChannel(std::uint32_t id) const noexcept { return id >= 1 && id <= channels.size(); }

  Options o;
  std::vector<Channel> channels;  ///< ids 1..N in order
  std::string server_info, advertise;
  net::io_context io{1};
  tcp::acceptor acceptor{io};
  net::steady_timer stop_timer{io};
  bool stopping = false;                     ///< network thread
  std::set<std::shared_ptr<Session>> sessions;  ///< network thread
  std::vector<std::atomic<int>> subscribers;    ///< by channel id - 1
  std::uint16_t bound_port = 0;
  std::atomic<std::uint64_t> connected{0}, now{0}, sent{0}, dropped{0};
  std::thread thread;
};

/// One client: the HTTP upgrade, the WebSocket, its subscriptions and its send queue. Lives on
/// the network thread only.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, FoxgloveServer::Impl& server) : ws_(std::move(socket)), server_(server) {}

  void start() {
    http::async_read(ws_.next_layer(), buffer_, request_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRequest(ec); });
  }

  /// The message's frame to this client, once per subscription of its channel.
  void send(const FoxgloveServer::Message& m) {
    for (const auto& [sub_id, channel_id] : subscriptions_) {
      if (channel_id != m.channel_id) continue;
      auto frame = std::make_shared<const std::string>(messageDataFrame(sub_id, m.timestamp_ns, m.payload));
      if (queued_bytes_ + frame->size() > server_.o.max_queued_bytes) {
        server_.dropped.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      server_.sent.fetch_add(1, std::memory_order_relaxed);
      queue(std::move(frame), true);
    }
  }

  /// Close with "going away" once what is queued is written.
  void shutdown() {
    closing_ = true;
    if (!open_) {
      beast::error_code ec;
      beast::get_lowest_layer(ws_).socket().close(ec);
      return;
    }
    if (!writing_) closeNow();
  }

 private:
  void onRequest(beast::error_code ec) {
    if (ec || closing_ || !websocket::is_upgrade(request_)) {
      finish();
      return;
    }
    const auto protocols = request_[http::field::sec_websocket_protocol];
    const bool offered = offers(std::string_view(protocols.data(), protocols.size()), kSubprotocol);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([offered](websocket::response_type& res) {
      res.set(http::field::server, "aerobat");
      if (offered) res.set(http::field::sec_websocket_protocol, std::string(kSubprotocol));
    }));
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code e) { self->onAccept(e); });
  }

  void onAccept(beast::error_code ec) {
    if (ec) {
      finish();
      return;
    }
    open_ = true;
    server_.connected.fetch_add(1, std::memory_order_relaxed);
    server_.now.fetch_add(1, std::memory_order_relaxed);
    queue(std::make_shared<const std::string>(server_.server_info), false);
    queue(std::make_shared<const std::string>(server_.advertise), false);
    if (closing_) {
      shutdown();
      return;
    }
    read();
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
  }

  void onRead(beast::error_code ec) {
    if (ec) {
      finish();
      return;
    }
    if (ws_.got_text()) handleText(beast::buffers_to_string(in_.data()));
    in_.consume(in_.size());  // binary client messages: this server advertises no clientPublish
    read();
  }

  void status(int level, const std::string& text) {
    queue(std::make_shared<const std::string>(statusMessage(level, text)), false);
  }

  void handleText(const std::string& text) {
    const ClientOp op = parseClientMessage(text);
    if (const auto* s = std::get_if<Subscribe>(&op)) {
      for (const auto& [sub_id, channel_id] : s->subscriptions) {
        if (subscriptions_.contains(sub_id)) {
          status(2, "subscription id " + std::to_string(sub_id) + " is in use");
        } else if (!server_.validChannel(channel_id)) {
          status(2, "no channel " + std::to_string(channel_id));
        } else {
          subscriptions_.emplace(sub_id, channel_id);
          server_.subscribers[channel_id - 1].fetch_add(1, std::memory_order_relaxed);
        }
      }
    } else if (const auto* u = std::get_if<Unsubscribe>(&op)) {
      for (const std::uint32_t sub_id : u->subscription_ids) {
        const auto it = subscriptions_.find(sub_id);
        if (it == subscriptions_.end()) continue;  // the spec allows it: nothing to do
        server_.subscribers[it->second - 1].fetch_sub(1, std::memory_order_relaxed);
        subscriptions_.erase(it);
      }
    } else {
      const auto& other = std::get<OtherOp>(op);
      status(1, other.error.empty() ? "op '" + other.op + "' is not supported by this server" : other.error);
    }
  }

  void queue(std::shared_ptr<const std::string> data, bool binary) {
    queued_bytes_ += data->size();
    out_.push_back({std::move(data), binary});
    if (!writing_) write();
  }

  void write() {
    if (out_.empty() || !open_ || close_sent_) return;
    writing_ = true;
    const Outgoing& f = out_.front();
    ws_.binary(f.binary);
    ws_.async_write(net::buffer(*f.data),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onWrite(ec); });
  }

  void onWrite(beast::error_code ec) {
    writing_ = false;
    if (finished_) return;  // the read side ended the session meanwhile
    if (ec) {
      finish();
      return;
    }
    queued_bytes_ -= out_.front().data->size();
    out_.pop_front();
    if (closing_ && out_.empty()) {
      closeNow();
    } else {
      write();
    }
  }

  void closeNow() {
    if (close_sent_) return;
    close_sent_ = true;
    ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {
      // The pending read ends with `closed` and finishes the session.
    });
  }

  /// The connection is over: release its subscriptions and leave the server's set.
  void finish() {
    if (finished_) return;
    finished_ = true;
    for (const auto& [sub_id, channel_id] : subscriptions_) {
      server_.subscribers[channel_id - 1].fetch_sub(1, std::memory_order_relaxed);
    }
    subscriptions_.clear();
    if (open_) server_.now.fetch_sub(1, std::memory_order_relaxed);
    open_ = false;
    out_.clear();
    queued_bytes_ = 0;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
    server_.onClosed(shared_from_this());
  }

  struct Outgoing {
    std::shared_ptr<const std::string> data;
    bool binary = false;
  };

  websocket::stream<beast::tcp_stream> ws_;
  FoxgloveServer::Impl& server_;
  beast::flat_buffer buffer_, in_;
  http::request<http::string_body> request_;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  ///< subscription id -> channel id
  std::deque<Outgoing> out_;
  std::size_t queued_bytes_ = 0;
  bool open_ = false, writing_ = false, closing_ = false, close_sent_ = false, finished_ = false;
};

FoxgloveServer::Impl::Impl(Options options, std::vector<Channel> channel_list)
    : o(std::move(options)), channels(std::move(channel_list)), subscribers(channels.size()) {
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i].id != i + 1) throw std::logic_error("FoxgloveServer: channel ids must be 1..N in order");
  }
  std::vector<AdvertisedChannel> adv;
  for (const auto& c : channels) adv.push_back({c.id, c.topic, c.schema_name, c.schema});
  advertise = advertiseMessage(adv);
  const auto session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  server_info = serverInfoMessage(o.name, o.metadata, session_id);
  const std::string where = o.address + ":" + std::to_string(o.port);
  try {
    const tcp::endpoint endpoint(net::ip::make_address(o.address), o.port);
    acceptor.open(endpoint.protocol());
    acceptor.set_option(net::socket_base::reuse_address(true));
    acceptor.bind(endpoint);
    acceptor.listen(net::socket_base::max_listen_connections);
    bound_port = acceptor.local_endpoint().port();
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("cannot listen on " + where + ": " + e.code().message());
  }
  accept();
  thread = std::thread([this] { io.run(); });
}

void FoxgloveServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec || stopping) return;  // the acceptor was closed
    auto s = std::make_shared<Session>(std::move(socket), *this);
    sessions.insert(s);
    s->start();
    accept();
  });
}

void FoxgloveServer::Impl::onClosed(const std::shared_ptr<Session>& s) {
  sessions.erase(s);
  if (stopping && sessions.empty()) stop_timer.cancel();
}

void FoxgloveServer::Impl::shutdown() {
  stopping = true;
  beast::error_code ec;
  acceptor.close(ec);
  if (sessions.empty()) return;
  // Clients that do not answer the close within 2 s are cut off.
  stop_timer.expires_after(std::chrono::seconds(2));
  stop_timer.async_wait([this](beast::error_code e) {
    if (!e) io.stop();
  });
  const auto all = sessions;  // shutdown() may finish a session, which leaves the set
  for (const auto& s : all) s->shutdown();
}

FoxgloveServer::FoxgloveServer(Options options, std::vector<Channel> channels)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(channels))) {}

FoxgloveServer::~FoxgloveServer() {
  net::post(impl_->io, [impl = impl_.get()] { impl->shutdown(); });
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint16_t FoxgloveServer::port() const noexcept { return impl_->bound_port; }

bool FoxgloveServer::subscribed(std::uint32_t channel_id) const noexcept {
  return impl_->validChannel(channel_id) && impl_->subscribers[channel_id - 1].load(std::memory_order_relaxed) > 0;
}

void FoxgloveServer::publish(std::vector<Message> batch) {
  if (batch.empty()) return;
  net::post(impl_->io, [impl = impl_.get(), b = std::move(batch)] {
    if (impl->stopping) return;
    for (const auto& m : b) {
      for (const auto& s : impl->sessions) s->send(m);
    }
  });
}

FoxgloveServer::Stats FoxgloveServer::stats() const noexcept {
  return {impl_->connected.load(), impl_->now.load(), impl_->sent.load(), impl_->dropped.load()};
}

}  // namespace aerobat::apps::foxglove
