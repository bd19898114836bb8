#pragma once
// Foxglove WebSocket protocol (subprotocol "foxglove.websocket.v1"): the server's
// JSON messages, the binary message-data frame, and a strict parser of what a client
// may send. Pure: no sockets, no DDS, no clocks. Design notes: docs/LIVE.md.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace rover::live {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

/// A server channel (one DDS topic).
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding = "cdr";
  std::string schema_name;
  std::string schema;
  std::string schema_encoding = "omgidl";
};

struct ServerInfo {
  std::string name;
  std::vector<std::string> capabilities;
  std::vector<std::string> supported_encodings;
  std::string session_id;
};

[[nodiscard]] std::string ServerInfoJson(const ServerInfo& info);
[[nodiscard]] std::string StatusJson(StatusLevel level, std::string_view message);
[[nodiscard]] std::string AdvertiseJson(const std::vector<Channel>& channels);
[[nodiscard]] std::string UnadvertiseJson(const std::vector<std::uint32_t>& channel_ids);

/// Binary opcode 0x01 server -> client: subscription id, receive time, payload.
void AppendMessageData(std::uint32_t subscription_id, std::uint64_t timestamp_ns, const std::byte* payload,
                       std::size_t size, std::string* frame);

// --- what a client sends ------------------------------------------------------------
struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel_id = 0;
};
struct SubscribeOp {
  std::vector<Subscription> subscriptions;
};
struct UnsubscribeOp {
  std::vector<std::uint32_t> subscription_ids;
};
struct ClientChannel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
};
struct ClientAdvertiseOp {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertiseOp {
  std::vector<std::uint32_t> channel_ids;
};
/// Binary opcode 0x01 client -> server: a message on an advertised client channel.
struct ClientMessageOp {
  std::uint32_t channel_id = 0;
  std::vector<std::byte> payload;
};
/// A well-formed request the server does not offer (parameters, services, ...).
struct UnsupportedOp {
  std::string op;
};
/// Anything malformed: the reason, for the client's status message.
struct ParseError {
  std::string message;
};

using ClientOp = std::variant<SubscribeOp, UnsubscribeOp, ClientAdvertiseOp, ClientUnadvertiseOp,
                              ClientMessageOp, UnsupportedOp, ParseError>;

/// Parses a text frame. Never throws; every malformed input is a ParseError.
[[nodiscard]] ClientOp ParseClientText(std::string_view text);
/// Parses a binary frame. Never throws.
[[nodiscard]] ClientOp ParseClientBinary(const std::byte* data, std::size_t size);

}  // namespace rover::live
