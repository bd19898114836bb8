#pragma once
// The Foxglove WebSocket server of rover-bridge live (websocketpp on standalone asio,
// one network thread, optional TLS). Channels and samples come in from any thread
// through a bounded inbox and never block the caller; each client has its own
// send-buffer limit, and what would exceed it is dropped and counted for that client
// alone, so a stalled client slows nobody else. Design notes: docs/LIVE.md.
//
//   ROVER_ASSIGN_OR_RETURN(auto server, live::Server::Start(options, &sink));
//   server->AddChannel({id, topic, "cdr", schema_name, schema_text});
//   server->Broadcast(id, receive_time_ns, bytes, size);   // from a DDS callback
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rover/common/status.hpp"
#include "rover/live/access.hpp"
#include "rover/live/client_publish.hpp"
#include "rover/live/protocol.hpp"

namespace rover::live {

struct ServerOptions {
  std::string address = "127.0.0.1";  ///< bind address; loopback unless told otherwise
  std::uint16_t port = 8765;          ///< 0 = any free port (see Server::port())
  std::string name = "rover-bridge";
  std::string tls_cert_path;  ///< PEM certificate chain; with tls_key_path: wss://
  std::string tls_key_path;   ///< PEM private key
  /// PEM CA certificate(s): with TLS, every client must present a certificate one of
  /// them signed (mutual TLS); refused in the TLS handshake otherwise. "" = none asked.
  std::string tls_client_ca_path;
  int max_clients = 8;  ///< more are refused at the handshake (HTTP 503)
  /// [bytes] per client: a message that would push the client's unsent data past this
  /// is dropped for that client and counted.
  std::size_t send_buffer_limit_bytes = std::size_t{4} * 1024 * 1024;
  /// [bytes] the kernel's send buffer of each client socket (SO_SNDBUF; 0 = the
  /// kernel's autotuning, which grows to tcp_wmem's maximum, 4 MiB here). Fixed, so
  /// a stalled client's backlog shows up in send_buffer_limit_bytes instead of
  /// hiding in the kernel for many seconds.
  std::size_t socket_send_buffer_bytes = 256 * 1024;
  /// [bytes] a client message larger than this is refused with a status.
  std::size_t max_client_message_bytes = 64 * 1024;
  /// [bytes] the DDS -> network-thread inbox; a sample arriving at a full inbox is
  /// dropped (and counted) rather than blocking the DDS callback.
  std::size_t inbox_limit_bytes = std::size_t{64} * 1024 * 1024;
  /// Topics clients may publish on (each must be IsPublishable); empty = no clientPublish.
  std::vector<std::string> allow_publish;
  /// Who may connect: a token, browser origins (access.hpp); refused at the handshake
  /// with HTTP 401 / 403.
  AccessPolicy access;
};

/// Publishes a converted client message on DDS; runs on the network thread. A refusal
/// is a Status whose message the client gets after "<topic>: publish failed: ".
class PublishSink {
 public:
  virtual ~PublishSink() = default;
  [[nodiscard]] virtual Status Publish(const std::string& topic, const PublishSample& sample) = 0;
};

struct ClientStats {
  std::uint32_t id = 0;
  std::string address;
  std::size_t subscriptions = 0;
  std::uint64_t sent = 0;     ///< message-data frames queued to the socket
  std::uint64_t dropped = 0;  ///< frames dropped at the send-buffer limit
  std::uint64_t bytes_sent = 0;
  std::size_t buffered_bytes = 0;  ///< unsent right now
  std::uint64_t statuses = 0;      ///< status messages sent to it
  std::uint64_t published = 0;     ///< its messages published on DDS
  std::uint64_t refused = 0;       ///< its requests or messages refused
};

struct ServerStats {
  std::size_t channels = 0;
  std::uint64_t connections = 0;  ///< accepted since start
  std::uint64_t rejected = 0;     ///< handshakes refused (access, subprotocol, max clients)
  std::uint64_t inbox_dropped = 0;
  std::uint64_t published = 0;
  std::uint64_t refused = 0;
  std::vector<ClientStats> clients;
};

class Server {
 public:
  /// Binds and starts the network thread. Errors: kInvalidArgument for a bad option
  /// (a topic not publishable, max_clients < 1, a TLS certificate without its key or an
  /// address that does not parse), kPermissionDenied for a TLS certificate or key that
  /// does not load, kUnavailable when the port cannot be listened on, kInternal when
  /// the network layer does not initialise.
  [[nodiscard]] static Result<std::unique_ptr<Server>> Start(const ServerOptions& options, PublishSink* sink);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  [[nodiscard]] std::uint16_t port() const;
  [[nodiscard]] bool tls() const;
  /// Advertises a channel to every client (and to each new one). Thread-safe.
  void AddChannel(const Channel& channel);
  /// Unadvertises it; its subscriptions end. Thread-safe.
  void RemoveChannel(std::uint32_t channel_id);
  /// Sends one sample to every client subscribed to the channel. Thread-safe, never
  /// blocks; cheap when nobody is subscribed.
  void Broadcast(std::uint32_t channel_id, std::uint64_t timestamp_ns, const std::byte* data,
                 std::size_t size);
  [[nodiscard]] ServerStats Stats() const;
  /// Closes every connection and joins the network thread. Idempotent.
  void Stop();

  class Impl;

 private:
  explicit Server(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// True for 127.0.0.0/8, ::1 and "localhost".
[[nodiscard]] bool IsLoopbackAddress(const std::string& address);

}  // namespace rover::live
