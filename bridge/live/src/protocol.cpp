#include "rover/live/protocol.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
#include <limits>

namespace rover::live {
namespace {

using nlohmann::json;

void PutU32(std::string* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void PutU64(std::string* out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
std::uint32_t GetU32(const std::byte* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::to_integer<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

// A JSON unsigned integer that fits in 32 bits; false for anything else (negative,
// fractional, string, too large).
bool GetId(const json& object, const char* key, std::uint32_t* out) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_unsigned()) return false;
  const auto value = it->get<std::uint64_t>();
  if (value > std::numeric_limits<std::uint32_t>::max()) return false;
  *out = static_cast<std::uint32_t>(value);
  return true;
}

bool GetString(const json& object, const char* key, std::string* out) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_string()) return false;
  *out = it->get<std::string>();
  return true;
}

ClientOp ParseSubscribe(const json& j) {
  const auto it = j.find("subscriptions");
  if (it == j.end() || !it->is_array()) return ParseError{"subscribe: 'subscriptions' must be an array"};
  SubscribeOp op;
  for (const auto& s : *it) {
    Subscription sub;
    if (!s.is_object() || !GetId(s, "id", &sub.id) || !GetId(s, "channelId", &sub.channel_id)) {
      return ParseError{"subscribe: each subscription needs unsigned 32-bit 'id' and 'channelId'"};
    }
    op.subscriptions.push_back(sub);
  }
  return op;
}

ClientOp ParseIdList(const json& j, const char* op_name, const char* key, std::vector<std::uint32_t>* out) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array()) {
    return ParseError{std::string(op_name) + ": '" + key + "' must be an array"};
  }
  for (const auto& v : *it) {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max()) {
      return ParseError{std::string(op_name) + ": '" + key + "' must hold unsigned 32-bit ids"};
    }
    out->push_back(static_cast<std::uint32_t>(v.get<std::uint64_t>()));
  }
  return UnsupportedOp{};  // placeholder: the caller builds the op
}

ClientOp ParseAdvertise(const json& j) {
  const auto it = j.find("channels");
  if (it == j.end() || !it->is_array()) return ParseError{"advertise: 'channels' must be an array"};
  ClientAdvertiseOp op;
  for (const auto& c : *it) {
    ClientChannel channel;
    if (!c.is_object() || !GetId(c, "id", &channel.id) || !GetString(c, "topic", &channel.topic) ||
        !GetString(c, "encoding", &channel.encoding)) {
      return ParseError{"advertise: each channel needs 'id' (unsigned), 'topic' and 'encoding' (strings)"};
    }
    (void)GetString(c, "schemaName", &channel.schema_name);
    op.channels.push_back(std::move(channel));
  }
  return op;
}

}  // namespace

std::string ServerInfoJson(const ServerInfo& info) {
  json j = {{"op", "serverInfo"},
            {"name", info.name},
            {"capabilities", info.capabilities},
            {"supportedEncodings", info.supported_encodings},
            {"metadata", json::object()},
            {"sessionId", info.session_id}};
  return j.dump();
}

std::string StatusJson(StatusLevel level, std::string_view message) {
  // Invalid UTF-8 (a client's garbage echoed in a message) is replaced, never thrown.
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", std::string(message)}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string AdvertiseJson(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string UnadvertiseJson(const std::vector<std::uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

void AppendMessageData(std::uint32_t subscription_id, std::uint64_t timestamp_ns, const std::byte* payload,
                       std::size_t size, std::string* frame) {
  frame->reserve(frame->size() + 13 + size);
  frame->push_back(static_cast<char>(0x01));
  PutU32(frame, subscription_id);
  PutU64(frame, timestamp_ns);
  frame->append(reinterpret_cast<const char*>(payload), size);
}

ClientOp ParseClientText(std::string_view text) {
  json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return ParseError{"invalid JSON"};
  if (!j.is_object()) return ParseError{"a text message must be a JSON object"};
  std::string op;
  if (!GetString(j, "op", &op)) return ParseError{"missing string field 'op'"};
  if (op == "subscribe") return ParseSubscribe(j);
  if (op == "unsubscribe") {
    UnsubscribeOp out;
    ClientOp r = ParseIdList(j, "unsubscribe", "subscriptionIds", &out.subscription_ids);
    if (std::holds_alternative<ParseError>(r)) return r;
    return out;
  }
  if (op == "advertise") return ParseAdvertise(j);
  if (op == "unadvertise") {
    ClientUnadvertiseOp out;
    ClientOp r = ParseIdList(j, "unadvertise", "channelIds", &out.channel_ids);
    if (std::holds_alternative<ParseError>(r)) return r;
    return out;
  }
  static const char* const kKnownUnsupported[] = {"getParameters",
                                                  "setParameters",
                                                  "subscribeParameterUpdates",
                                                  "unsubscribeParameterUpdates",
                                                  "subscribeConnectionGraph",
                                                  "unsubscribeConnectionGraph",
                                                  "fetchAsset"};
  for (const char* name : kKnownUnsupported) {
    if (op == name) return UnsupportedOp{op};
  }
  return ParseError{"unknown op '" + op.substr(0, 64) + "'"};
}

ClientOp ParseClientBinary(const std::byte* data, std::size_t size) {
  if (size < 1) return ParseError{"empty binary message"};
  const auto opcode = std::to_integer<std::uint8_t>(data[0]);
  if (opcode == 0x01) {
    if (size < 5) return ParseError{"binary message data shorter than its 5-byte header"};
    ClientMessageOp op;
    op.channel_id = GetU32(data + 1);
    op.payload.assign(data + 5, data + size);
    return op;
  }
  if (opcode == 0x02) return UnsupportedOp{"serviceCallRequest"};
  return ParseError{"unknown binary opcode " + std::to_string(opcode)};
}

}  // namespace rover::live
