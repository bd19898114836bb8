#include "rover/live/server.hpp"

#define ASIO_STANDALONE 1
#include <websocketpp/config/asio.hpp>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>
#include <utility>
#include <variant>

#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"

namespace rover::live {
namespace {

using websocketpp::connection_hdl;
namespace asio = websocketpp::lib::asio;

// What other threads hand to the network thread.
struct AddEvent {
  Channel channel;
};
struct RemoveEvent {
  std::uint32_t channel_id = 0;
};
struct SampleEvent {
  std::uint32_t channel_id = 0;
  std::uint64_t timestamp_ns = 0;
  std::vector<std::byte> bytes;
};
using Event = std::variant<AddEvent, RemoveEvent, SampleEvent>;

struct ClientChannelState {
  ClientChannel channel;
};

struct ClientState {
  std::uint32_t id = 0;
  std::string address;
  std::map<std::uint32_t, std::uint32_t> subscription_by_channel;  // channel id -> subscription id
  std::map<std::uint32_t, std::uint32_t> channel_by_subscription;
  std::map<std::uint32_t, ClientChannel> client_channels;  // client channel id -> advertisement
  std::set<std::string> refused_advertisements;            // topics already told so
  ClientStats stats;
};

}  // namespace

class Server::Impl {
 public:
  virtual ~Impl() = default;
  virtual Status Listen() = 0;
  virtual void Run() = 0;
  virtual void Shutdown() = 0;  // network thread
  virtual std::uint16_t port() const = 0;
  virtual bool tls() const = 0;

  void Post(Event event, std::size_t bytes) {
    bool wake = false;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      if (std::holds_alternative<SampleEvent>(event) && inbox_bytes_ + bytes > options_.inbox_limit_bytes) {
        inbox_dropped_.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      inbox_bytes_ += bytes;
      wake = inbox_.empty();
      inbox_.push_back(std::move(event));
    }
    // One wake-up per batch, not per sample: the network thread drains all at once.
    if (wake) asio::post(io_, [this] { Drain(); });
  }

  void Broadcast(std::uint32_t channel_id, std::uint64_t timestamp_ns, const std::byte* data,
                 std::size_t size) {
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      if (subscribed_.count(channel_id) == 0) return;  // nobody wants it: no copy at all
    }
    SampleEvent event;
    event.channel_id = channel_id;
    event.timestamp_ns = timestamp_ns;
    event.bytes.assign(data, data + size);
    Post(std::move(event), size);
  }

  ServerStats Stats() const {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ServerStats s = stats_;
    s.inbox_dropped = inbox_dropped_.load();
    return s;
  }

  void StartThread() {
    thread_ = std::thread([this] {
      try {
        Run();
      } catch (const std::exception& e) {
        ROVER_LOG_ERROR("live server network thread stopped: {}", e.what());
      }
    });
  }

  void Stop() {
    if (stopped_) return;
    stopped_ = true;
    asio::post(io_, [this] { Shutdown(); });
    // Connections get a moment to close cleanly; then the loop is stopped regardless.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!io_.stopped() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }

 protected:
  explicit Impl(ServerOptions options, PublishSink* sink) : options_(std::move(options)), sink_(sink) {
    std::random_device rd;
    session_id_ = std::to_string(rover::SystemClock::Instance().WallNs()) + "-" + std::to_string(rd());
    allow_.insert(options_.allow_publish.begin(), options_.allow_publish.end());
  }

  // --- called by the transport-specific part on the network thread ---------------
  virtual void SendText(connection_hdl hdl, const std::string& text) = 0;
  virtual void SendBinary(connection_hdl hdl, const std::string& frame) = 0;
  virtual std::size_t Buffered(connection_hdl hdl) = 0;

  bool CanAccept() const { return static_cast<int>(clients_.size()) < options_.max_clients; }

  void OnOpen(connection_hdl hdl, std::string address) {
    ClientState client;
    client.id = next_client_id_++;
    client.address = std::move(address);
    client.stats.id = client.id;
    client.stats.address = client.address;
    ROVER_LOG_INFO("live: client {} connected from {}", client.id, client.address);
    auto [it, inserted] = clients_.emplace(hdl, std::move(client));
    (void)inserted;
    ServerInfo info;
    info.name = options_.name;
    if (!allow_.empty()) info.capabilities.push_back("clientPublish");
    info.supported_encodings = {"json", "cdr"};
    info.session_id = session_id_;
    SendText(hdl, ServerInfoJson(info));
    if (!allow_.empty()) {
      std::string allowed;
      for (const auto& t : allow_) allowed += (allowed.empty() ? "" : ", ") + t;
      SendStatus(hdl, it->second, StatusLevel::kInfo, "clients may publish on: " + allowed);
    }
    if (!channels_.empty()) {
      std::vector<Channel> list;
      for (const auto& [id, c] : channels_) list.push_back(c);
      SendText(hdl, AdvertiseJson(list));
    }
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.connections;
    }
    PublishStats();
  }

  void OnClose(connection_hdl hdl) {
    const auto it = clients_.find(hdl);
    if (it == clients_.end()) return;
    ROVER_LOG_INFO("live: client {} ({}) disconnected: {} sent, {} dropped", it->second.id,
                   it->second.address, it->second.stats.sent, it->second.stats.dropped);
    for (const auto& [channel, sub] : it->second.subscription_by_channel) Unsubscribed(channel);
    clients_.erase(it);
    PublishStats();
  }

  void Rejected() {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.rejected;
  }

  // The client that sent an accepted message; nullptr when it is gone or the message
  // is over the size limit (then refused).
  ClientState* AcceptedSender(connection_hdl hdl, const std::string& payload) {
    const auto it = clients_.find(hdl);
    if (it == clients_.end()) return nullptr;
    ClientState& client = it->second;
    if (payload.size() > options_.max_client_message_bytes) {
      Refuse(hdl, client,
             "message of " + std::to_string(payload.size()) + " bytes exceeds the limit of " +
                 std::to_string(options_.max_client_message_bytes));
      return nullptr;
    }
    return &client;
  }

  void OnText(connection_hdl hdl, const std::string& payload) {
    if (ClientState* client = AcceptedSender(hdl, payload)) Handle(hdl, *client, ParseClientText(payload));
  }

  void OnBinary(connection_hdl hdl, const std::string& payload) {
    if (ClientState* client = AcceptedSender(hdl, payload)) {
      Handle(hdl, *client,
             ParseClientBinary(reinterpret_cast<const std::byte*>(payload.data()), payload.size()));
    }
  }

  void Shutdown_Common() {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    inbox_.clear();
    inbox_bytes_ = 0;
  }

  asio::io_context io_;
  ServerOptions options_;
  std::map<connection_hdl, ClientState, std::owner_less<connection_hdl>> clients_;

 private:
  void SendStatus(connection_hdl hdl, ClientState& client, StatusLevel level, const std::string& message) {
    // A client that floods bad input and never reads gets no unbounded queue either.
    if (Buffered(hdl) > options_.send_buffer_limit_bytes) {
      ++client.stats.dropped;
      return;
    }
    ++client.stats.statuses;
    SendText(hdl, StatusJson(level, message));
  }

  void Refuse(connection_hdl hdl, ClientState& client, const std::string& message) {
    CountRefusal(client, message);
    SendStatus(hdl, client, StatusLevel::kError, message);
  }

  void CountRefusal(ClientState& client, const std::string& message) {
    ++client.stats.refused;
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.refused;
    }
    ROVER_LOG_DEBUG("live: client {}: {}", client.id, message);
  }

  // A viewer advertises its panels' default publish topics on every connect (a 3D
  // panel's /clicked_point, /initialpose, ...) without meaning to publish: a warning,
  // once per topic and client, not an error on every attempt.
  void RefuseAdvertisement(connection_hdl hdl, ClientState& client, const std::string& topic,
                           const std::string& message) {
    CountRefusal(client, message);
    if (client.refused_advertisements.insert(topic.substr(0, 128)).second) {
      SendStatus(hdl, client, StatusLevel::kWarning, message);
    }
  }

  void Handle(connection_hdl hdl, ClientState& client, const ClientOp& op) {
    if (const auto* e = std::get_if<ParseError>(&op)) return Refuse(hdl, client, e->message);
    if (const auto* u = std::get_if<UnsupportedOp>(&op)) {
      return Refuse(hdl, client, "'" + u->op + "' is not supported by this server");
    }
    if (const auto* s = std::get_if<SubscribeOp>(&op)) return Subscribe(hdl, client, *s);
    if (const auto* u = std::get_if<UnsubscribeOp>(&op)) return Unsubscribe(hdl, client, *u);
    if (const auto* a = std::get_if<ClientAdvertiseOp>(&op)) return ClientAdvertise(hdl, client, *a);
    if (const auto* u = std::get_if<ClientUnadvertiseOp>(&op)) return ClientUnadvertise(hdl, client, *u);
    if (const auto* m = std::get_if<ClientMessageOp>(&op)) return ClientMessage(hdl, client, *m);
  }

  void Subscribe(connection_hdl hdl, ClientState& client, const SubscribeOp& op) {
    for (const auto& sub : op.subscriptions) {
      if (channels_.count(sub.channel_id) == 0) {
        Refuse(hdl, client, "subscribe: unknown channel " + std::to_string(sub.channel_id));
        continue;
      }
      if (client.channel_by_subscription.count(sub.id) != 0) {
        Refuse(hdl, client, "subscribe: subscription id " + std::to_string(sub.id) + " is already in use");
        continue;
      }
      if (client.subscription_by_channel.count(sub.channel_id) != 0) {
        Refuse(hdl, client, "subscribe: already subscribed to channel " + std::to_string(sub.channel_id));
        continue;
      }
      client.subscription_by_channel[sub.channel_id] = sub.id;
      client.channel_by_subscription[sub.id] = sub.channel_id;
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      ++subscribed_[sub.channel_id];
    }
    client.stats.subscriptions = client.subscription_by_channel.size();
  }

  void Unsubscribe(connection_hdl hdl, ClientState& client, const UnsubscribeOp& op) {
    for (const std::uint32_t id : op.subscription_ids) {
      const auto it = client.channel_by_subscription.find(id);
      if (it == client.channel_by_subscription.end()) {
        Refuse(hdl, client, "unsubscribe: unknown subscription " + std::to_string(id));
        continue;
      }
      client.subscription_by_channel.erase(it->second);
      Unsubscribed(it->second);
      client.channel_by_subscription.erase(it);
    }
    client.stats.subscriptions = client.subscription_by_channel.size();
  }

  void Unsubscribed(std::uint32_t channel_id) {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    const auto it = subscribed_.find(channel_id);
    if (it != subscribed_.end() && --it->second <= 0) subscribed_.erase(it);
  }

  std::string AllowedList() const {
    std::string list;
    for (const auto& t : allow_) list += (list.empty() ? "" : ", ") + t;
    return list;
  }

  void ClientAdvertise(connection_hdl hdl, ClientState& client, const ClientAdvertiseOp& op) {
    for (const auto& channel : op.channels) {
      if (allow_.empty()) {
        RefuseAdvertisement(
            hdl, client, channel.topic,
            "advertise " + channel.topic.substr(0, 128) +
                ": client publish is disabled on this server (rover-bridge live --allow-publish "
                "TOPIC enables it for rt/cmd_vel, rt/rover/cmd, rt/rover/estop)");
        continue;
      }
      if (allow_.count(channel.topic) == 0) {
        RefuseAdvertisement(hdl, client, channel.topic,
                            "advertise: publishing on '" + channel.topic.substr(0, 128) +
                                "' is not allowed (allowed: " + AllowedList() + ")");
        continue;
      }
      if (channel.encoding != "json" && channel.encoding != "cdr") {
        Refuse(hdl, client,
               "advertise: unsupported encoding '" + channel.encoding.substr(0, 32) + "' on " +
                   channel.topic + " (json or cdr)");
        continue;
      }
      if (client.client_channels.count(channel.id) != 0) {
        Refuse(hdl, client,
               "advertise: client channel id " + std::to_string(channel.id) + " is already in use");
        continue;
      }
      client.client_channels[channel.id] = channel;
      ROVER_LOG_INFO("live: client {} advertised {} ({}) as channel {}", client.id, channel.topic,
                     channel.encoding, channel.id);
    }
  }

  void ClientUnadvertise(connection_hdl hdl, ClientState& client, const ClientUnadvertiseOp& op) {
    for (const std::uint32_t id : op.channel_ids) {
      if (client.client_channels.erase(id) == 0) {
        Refuse(hdl, client, "unadvertise: unknown client channel " + std::to_string(id));
      }
    }
  }

  void ClientMessage(connection_hdl hdl, ClientState& client, const ClientMessageOp& op) {
    if (allow_.empty()) return Refuse(hdl, client, "client publish is disabled on this server");
    const auto it = client.client_channels.find(op.channel_id);
    if (it == client.client_channels.end()) {
      return Refuse(
          hdl, client,
          "message on unknown client channel " + std::to_string(op.channel_id) + " (advertise it first)");
    }
    const ClientChannel& channel = it->second;
    ConvertContext context;
    context.now_ns = rover::SystemClock::Instance().WallNs();
    const auto sample =
        ConvertClientMessage(channel.topic, channel.encoding, op.payload.data(), op.payload.size(), context);
    if (!sample.ok()) {
      return Refuse(hdl, client,
                    channel.topic + ": " + sample.status().message() + "; nothing was published");
    }
    const Status published = sink_ == nullptr ? Status(StatusCode::kUnavailable, "no DDS publisher")
                                              : sink_->Publish(channel.topic, *sample);
    if (!published.ok())
      return Refuse(hdl, client, channel.topic + ": publish failed: " + published.message());
    ++client.stats.published;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.published;
  }

  // Network thread: everything the other threads queued since the last drain.
  void Drain() {
    std::deque<Event> batch;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      batch.swap(inbox_);
      inbox_bytes_ = 0;
    }
    std::vector<Channel> added;
    std::vector<std::uint32_t> removed;
    auto flush_adverts = [&] {
      if (!added.empty()) {
        const std::string text = AdvertiseJson(added);
        for (auto& [hdl, client] : clients_) SendText(hdl, text);
        added.clear();
      }
      if (!removed.empty()) {
        const std::string text = UnadvertiseJson(removed);
        for (auto& [hdl, client] : clients_) SendText(hdl, text);
        removed.clear();
      }
    };
    for (auto& event : batch) {
      if (auto* a = std::get_if<AddEvent>(&event)) {
        channels_[a->channel.id] = a->channel;
        added.push_back(a->channel);
      } else if (auto* r = std::get_if<RemoveEvent>(&event)) {
        if (channels_.erase(r->channel_id) == 0) continue;
        for (auto& [hdl, client] : clients_) {
          const auto sub = client.subscription_by_channel.find(r->channel_id);
          if (sub == client.subscription_by_channel.end()) continue;
          client.channel_by_subscription.erase(sub->second);
          client.subscription_by_channel.erase(sub);
          client.stats.subscriptions = client.subscription_by_channel.size();
          Unsubscribed(r->channel_id);
        }
        removed.push_back(r->channel_id);
      } else if (auto* s = std::get_if<SampleEvent>(&event)) {
        flush_adverts();  // a channel is advertised before its first message
        SendSample(*s);
      }
    }
    flush_adverts();
    PublishStats();
  }

  void SendSample(const SampleEvent& s) {
    for (auto& [hdl, client] : clients_) {
      const auto sub = client.subscription_by_channel.find(s.channel_id);
      if (sub == client.subscription_by_channel.end()) continue;
      const std::size_t frame_size = 13 + s.bytes.size();
      if (Buffered(hdl) + frame_size > options_.send_buffer_limit_bytes) {
        ++client.stats.dropped;  // this client is behind: it alone loses the sample
        continue;
      }
      frame_.clear();
      AppendMessageData(sub->second, s.timestamp_ns, s.bytes.data(), s.bytes.size(), &frame_);
      SendBinary(hdl, frame_);
      ++client.stats.sent;
      client.stats.bytes_sent += frame_size;
    }
  }

  void PublishStats() {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.channels = channels_.size();
    stats_.clients.clear();
    for (auto& [hdl, client] : clients_) {
      client.stats.buffered_bytes = Buffered(hdl);
      stats_.clients.push_back(client.stats);
    }
  }

  PublishSink* sink_;
  std::set<std::string> allow_;
  std::string session_id_;
  std::uint32_t next_client_id_ = 1;
  std::map<std::uint32_t, Channel> channels_;  // network thread
  std::string frame_;                          // scratch, network thread

  mutable std::mutex inbox_mutex_;
  std::deque<Event> inbox_;
  std::size_t inbox_bytes_ = 0;
  std::map<std::uint32_t, int> subscribed_;  // channel -> subscriber count (under inbox_mutex_)
  std::atomic<std::uint64_t> inbox_dropped_{0};

  mutable std::mutex stats_mutex_;
  ServerStats stats_;
  std::thread thread_;
  bool stopped_ = false;
};

namespace {

template <class Config>
class TransportImpl final : public Server::Impl {
 public:
  using Endpoint = websocketpp::server<Config>;
  using MessagePtr = typename Endpoint::message_ptr;

  TransportImpl(ServerOptions options, PublishSink* sink, std::shared_ptr<asio::ssl::context> tls_context)
      : Impl(std::move(options), sink), tls_context_(std::move(tls_context)) {}

  Status Listen() override {
    endpoint_.clear_access_channels(websocketpp::log::alevel::all);
    endpoint_.clear_error_channels(websocketpp::log::elevel::all);
    std::error_code ec;
    endpoint_.init_asio(&io_, ec);
    if (ec) return Status(StatusCode::kInternal, "cannot initialise the network layer: " + ec.message());
    endpoint_.set_reuse_addr(true);
    // A hard ceiling well above the refused-with-status limit: websocketpp closes
    // the connection (1009) above it instead of buffering a huge frame.
    endpoint_.set_max_message_size(std::max<std::size_t>(options_.max_client_message_bytes * 16, 1 << 20));
    endpoint_.set_validate_handler([this](connection_hdl hdl) { return Validate(hdl); });
    endpoint_.set_open_handler([this](connection_hdl hdl) {
      std::error_code e;
      auto con = endpoint_.get_con_from_hdl(hdl, e);
      OnOpen(hdl, e ? std::string("?") : con->get_remote_endpoint());
    });
    endpoint_.set_close_handler([this](connection_hdl hdl) { OnClose(hdl); });
    endpoint_.set_fail_handler([this](connection_hdl hdl) { OnFail(hdl); });
    endpoint_.set_message_handler([this](connection_hdl hdl, MessagePtr msg) {
      if (msg->get_opcode() == websocketpp::frame::opcode::text) {
        OnText(hdl, msg->get_payload());
      } else {
        OnBinary(hdl, msg->get_payload());
      }
    });
    SetTls();
    SetSocketOptions();
    asio::ip::address address =
        asio::ip::make_address(options_.address == "localhost" ? "127.0.0.1" : options_.address, ec);
    if (ec) {
      return Status(StatusCode::kInvalidArgument,
                    "invalid --address '" + options_.address + "': " + ec.message());
    }
    endpoint_.listen(asio::ip::tcp::endpoint(address, options_.port), ec);
    if (ec) {
      return Status(StatusCode::kUnavailable, "cannot listen on " + options_.address + ":" +
                                                  std::to_string(options_.port) + ": " + ec.message());
    }
    endpoint_.start_accept(ec);
    if (ec) return Status(StatusCode::kUnavailable, "cannot accept connections: " + ec.message());
    const auto local = endpoint_.get_local_endpoint(ec);
    port_ = ec ? options_.port : local.port();
    return Status::Ok();
  }

  void Run() override { endpoint_.run(); }

  void Shutdown() override {
    std::error_code ec;
    endpoint_.stop_listening(ec);
    for (auto& [hdl, client] : clients_) {
      endpoint_.close(hdl, websocketpp::close::status::going_away, "server shutting down", ec);
    }
    Shutdown_Common();
  }

  std::uint16_t port() const override { return port_; }
  bool tls() const override { return tls_context_ != nullptr; }

 protected:
  void SendText(connection_hdl hdl, const std::string& text) override {
    std::error_code ec;
    endpoint_.send(hdl, text, websocketpp::frame::opcode::text, ec);
  }
  void SendBinary(connection_hdl hdl, const std::string& frame) override {
    std::error_code ec;
    endpoint_.send(hdl, frame, websocketpp::frame::opcode::binary, ec);
  }
  std::size_t Buffered(connection_hdl hdl) override {
    std::error_code ec;
    auto con = endpoint_.get_con_from_hdl(hdl, ec);
    return ec ? 0 : con->get_buffered_amount();
  }

 private:
  // A connection that never opened. Only a TLS handshake the server refused (no or
  // an untrusted client certificate) is news: the handshake refusals of Validate are
  // logged there.
  void OnFail(connection_hdl hdl) {
    if (options_.tls_client_ca_path.empty()) return;
    std::error_code ec;
    auto con = endpoint_.get_con_from_hdl(hdl, ec);
    if (ec || !con->get_transport_ec()) return;
    const std::string remote = con->get_remote_endpoint();
    const std::string reason = con->get_transport_ec().message();
    if (refusals_logged_.insert(remote.substr(0, remote.rfind(':')) + " tls " + reason).second) {
      ROVER_LOG_WARN(
          "live: refused a TLS connection from {}: {} (a client certificate signed by {} is needed)", remote,
          reason, options_.tls_client_ca_path);
    }
    Rejected();
  }

  bool Validate(connection_hdl hdl) {
    std::error_code ec;
    auto con = endpoint_.get_con_from_hdl(hdl, ec);
    if (ec) return false;
    const AccessDecision access = CheckHandshake(
        options_.access,
        {con->get_resource(), con->get_request_header("Origin"), con->get_request_header("Authorization")});
    if (!access.allowed()) {
      // Once per client host and reason: a viewer retrying every second must not flood the log.
      const std::string remote = con->get_remote_endpoint();
      if (refusals_logged_.insert(remote.substr(0, remote.rfind(':')) + " " + access.reason).second) {
        ROVER_LOG_WARN("live: refused a connection from {}: {} (HTTP {})", remote, access.reason,
                       access.http_status);
      }
      con->set_status(access.http_status == 401 ? websocketpp::http::status_code::unauthorized
                                                : websocketpp::http::status_code::forbidden);
      Rejected();
      return false;
    }
    bool offered = false;
    for (const auto& p : con->get_requested_subprotocols()) offered = offered || p == kSubprotocol;
    if (!offered) {
      ROVER_LOG_WARN("live: refused a connection from {} without subprotocol {}", con->get_remote_endpoint(),
                     kSubprotocol);
      Rejected();
      return false;
    }
    if (!CanAccept()) {
      ROVER_LOG_WARN("live: refused a connection from {}: {} clients already (--max-clients)",
                     con->get_remote_endpoint(), options_.max_clients);
      con->set_status(websocketpp::http::status_code::service_unavailable);
      Rejected();
      return false;
    }
    con->select_subprotocol(std::string(kSubprotocol), ec);
    return !ec;
  }

  void SetTls();

  // Set on the listening socket before bind: accepted sockets inherit it (Linux).
  void SetSocketOptions() {
    const std::size_t bytes = options_.socket_send_buffer_bytes;
    endpoint_.set_tcp_pre_bind_handler([bytes](auto acceptor) {
      std::error_code ec;
      if (bytes > 0) acceptor->set_option(asio::socket_base::send_buffer_size(static_cast<int>(bytes)), ec);
      acceptor->set_option(asio::ip::tcp::no_delay(true), ec);
      return std::error_code();
    });
  }

  Endpoint endpoint_;
  std::shared_ptr<asio::ssl::context> tls_context_;
  std::uint16_t port_ = 0;
  std::set<std::string> refusals_logged_;  // "<host> <reason>", network thread only
};

template <>
void TransportImpl<websocketpp::config::asio>::SetTls() {}

template <>
void TransportImpl<websocketpp::config::asio_tls>::SetTls() {
  endpoint_.set_tls_init_handler([ctx = tls_context_](connection_hdl) { return ctx; });
}

}  // namespace

Result<std::unique_ptr<Server>> Server::Start(const ServerOptions& options, PublishSink* sink) {
  for (const auto& topic : options.allow_publish) {
    if (!IsPublishable(topic)) {
      return Status(StatusCode::kInvalidArgument,
                    "--allow-publish " + topic +
                        ": clients may only publish on rt/cmd_vel, rt/rover/cmd, rt/rover/estop");
    }
  }
  if (options.max_clients < 1)
    return Status(StatusCode::kInvalidArgument, "--max-clients must be at least 1");
  if (options.tls_cert_path.empty() != options.tls_key_path.empty()) {
    return Status(StatusCode::kInvalidArgument, "TLS needs both --tls-cert and --tls-key");
  }
  if (!options.tls_client_ca_path.empty() && options.tls_cert_path.empty()) {
    return Status(StatusCode::kInvalidArgument, "--tls-client-ca needs TLS: give --tls-cert and --tls-key");
  }
  std::unique_ptr<Impl> impl;
  if (!options.tls_cert_path.empty()) {
    auto context = std::make_shared<asio::ssl::context>(asio::ssl::context::tls_server);
    std::error_code ec;
    context->set_options(asio::ssl::context::default_workarounds | asio::ssl::context::no_sslv2 |
                             asio::ssl::context::no_sslv3 | asio::ssl::context::no_tlsv1 |
                             asio::ssl::context::no_tlsv1_1,
                         ec);
    context->use_certificate_chain_file(options.tls_cert_path, ec);
    if (ec) {
      return Status(StatusCode::kPermissionDenied,
                    "cannot load the TLS certificate " + options.tls_cert_path + ": " + ec.message());
    }
    context->use_private_key_file(options.tls_key_path, asio::ssl::context::pem, ec);
    if (ec) {
      return Status(StatusCode::kPermissionDenied,
                    "cannot load the TLS key " + options.tls_key_path + ": " + ec.message());
    }
    if (!options.tls_client_ca_path.empty()) {
      context->load_verify_file(options.tls_client_ca_path, ec);
      if (ec) {
        return Status(StatusCode::kPermissionDenied,
                      "cannot load the client CA " + options.tls_client_ca_path + ": " + ec.message());
      }
      context->set_verify_mode(asio::ssl::verify_peer | asio::ssl::verify_fail_if_no_peer_cert, ec);
      if (ec) return Status(StatusCode::kInternal, "cannot ask for client certificates: " + ec.message());
      // With client verification OpenSSL resumes a session only under a session id
      // context; without one a browser's second connection (a resumption) would fail.
      static constexpr unsigned char kSessionContext[] = "rover-bridge-live";
      if (SSL_CTX_set_session_id_context(context->native_handle(), kSessionContext,
                                         sizeof kSessionContext - 1) != 1) {
        return Status(StatusCode::kInternal, "cannot set the TLS session id context");
      }
    }
    impl = std::make_unique<TransportImpl<websocketpp::config::asio_tls>>(options, sink, std::move(context));
  } else {
    impl = std::make_unique<TransportImpl<websocketpp::config::asio>>(options, sink, nullptr);
  }
  ROVER_RETURN_IF_ERROR(impl->Listen());
  impl->StartThread();
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Server::~Server() { Stop(); }
std::uint16_t Server::port() const { return impl_->port(); }
bool Server::tls() const { return impl_->tls(); }
void Server::AddChannel(const Channel& channel) { impl_->Post(AddEvent{channel}, 0); }
void Server::RemoveChannel(std::uint32_t channel_id) { impl_->Post(RemoveEvent{channel_id}, 0); }
void Server::Broadcast(std::uint32_t channel_id, std::uint64_t timestamp_ns, const std::byte* data,
                       std::size_t size) {
  impl_->Broadcast(channel_id, timestamp_ns, data, size);
}
ServerStats Server::Stats() const { return impl_->Stats(); }
void Server::Stop() { impl_->Stop(); }

bool IsLoopbackAddress(const std::string& address) {
  if (address == "localhost") return true;
  std::error_code ec;
  const auto parsed = asio::ip::make_address(address, ec);
  return !ec && parsed.is_loopback();
}

}  // namespace rover::live
