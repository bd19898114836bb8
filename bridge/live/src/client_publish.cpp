#include "rover/live/client_publish.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <exception>
#include <initializer_list>
#include <limits>

#include "rover/idl/topics.hpp"

namespace rover::live {
namespace {

using nlohmann::json;

// Every key of `object` must be one of `allowed` (a misspelt field is an error, not a
// silently ignored zero).
bool OnlyKeys(const json& object, std::initializer_list<const char*> allowed, const std::string& where,
              std::string* error) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    for (const char* name : allowed) known = known || it.key() == name;
    if (!known) {
      *error = where + ": unknown field '" + it.key().substr(0, 64) + "'";
      return false;
    }
  }
  return true;
}

bool FiniteNumber(const json& object, const char* key, double* out, const std::string& where,
                  std::string* error, bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (!required) return true;
    *error = where + ": missing field '" + key + "'";
    return false;
  }
  if (!it->is_number()) {
    *error = where + "." + key + " must be a number";
    return false;
  }
  const double v = it->get<double>();
  if (!std::isfinite(v)) {
    *error = where + "." + key + " is not finite";
    return false;
  }
  *out = v;
  return true;
}

// {"x":..,"y":..,"z":..}; missing components are 0 (Foxglove's Publish panel
// templates may leave them out), anything else is checked.
template <class Vec>
bool ParseVector(const json& parent, const char* key, Vec* out, const std::string& where, std::string* error,
                 bool required) {
  const auto it = parent.find(key);
  const std::string here = where + "." + key;
  if (it == parent.end()) {
    if (!required) return true;
    *error = where + ": missing field '" + key + "'";
    return false;
  }
  if (!it->is_object()) {
    *error = here + " must be an object {x, y, z}";
    return false;
  }
  if (!OnlyKeys(*it, {"x", "y", "z"}, here, error)) return false;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  if (!FiniteNumber(*it, "x", &x, here, error, false) || !FiniteNumber(*it, "y", &y, here, error, false) ||
      !FiniteNumber(*it, "z", &z, here, error, false)) {
    return false;
  }
  out->x(x);
  out->y(y);
  out->z(z);
  return true;
}

bool GetString(const json& object, const char* key, std::string* out, const std::string& where,
               std::string* error, bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (required) *error = where + ": missing field '" + key + "'";
    return !required;
  }
  if (!it->is_string()) {
    *error = where + "." + key + " must be a string";
    return false;
  }
  *out = it->get<std::string>();
  return true;
}

bool GetBool(const json& object, const char* key, bool* out, const std::string& where, std::string* error) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_boolean()) {
    *error = where + ": '" + key + "' must be given as true or false";
    return false;
  }
  *out = it->get<bool>();
  return true;
}

bool GetUnsigned(const json& object, const char* key, std::uint64_t* out, const std::string& where,
                 std::string* error, bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (required) *error = where + ": missing field '" + key + "'";
    return !required;
  }
  if (!it->is_number_unsigned()) {
    *error = where + "." + key + " must be a non-negative integer";
    return false;
  }
  *out = it->get<std::uint64_t>();
  return true;
}

bool GetSigned(const json& object, const char* key, std::int64_t* out, const std::string& where,
               std::string* error) {
  const auto it = object.find(key);
  if (it == object.end()) return true;
  if (!it->is_number_integer() ||
      (it->is_number_unsigned() &&
       it->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))) {
    *error = where + "." + key + " must be an integer";
    return false;
  }
  *out = it->get<std::int64_t>();
  return true;
}

std::optional<PublishSample> TwistFromJson(const json& j, std::string* error) {
  const std::string where = "Twist";
  if (!OnlyKeys(j, {"linear", "angular"}, where, error)) return std::nullopt;
  if (!j.contains("linear") && !j.contains("angular")) {
    *error = "Twist: needs 'linear' and/or 'angular'";
    return std::nullopt;
  }
  geometry_msgs::msg::dds_::Twist_ twist;
  if (!ParseVector(j, "linear", &twist.linear(), where, error, false) ||
      !ParseVector(j, "angular", &twist.angular(), where, error, false)) {
    return std::nullopt;
  }
  return PublishSample{twist};
}

std::optional<PublishSample> CommandFromJson(const json& j, const ConvertContext& context,
                                             std::string* error) {
  const std::string where = "BodyTwistCommand";
  if (!OnlyKeys(j, {"vehicle_id", "stamp_ns", "seq", "operator_id", "twist", "enable"}, where, error)) {
    return std::nullopt;
  }
  rover::msg::BodyTwistCommand cmd;
  std::string vehicle_id;
  std::string operator_id = context.default_operator_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = context.now_ns;
  bool enable = false;
  if (!GetString(j, "vehicle_id", &vehicle_id, where, error, true) ||
      !GetString(j, "operator_id", &operator_id, where, error, false) ||
      !GetUnsigned(j, "seq", &seq, where, error, true) ||
      !GetSigned(j, "stamp_ns", &stamp_ns, where, error) || !GetBool(j, "enable", &enable, where, error)) {
    return std::nullopt;
  }
  const auto twist = j.find("twist");
  if (twist != j.end()) {
    if (!twist->is_object()) {
      *error = where + ".twist must be an object";
      return std::nullopt;
    }
    const std::string here = where + ".twist";
    if (!OnlyKeys(*twist, {"angular_radps", "linear_mps"}, here, error) ||
        !ParseVector(*twist, "angular_radps", &cmd.twist().angular_radps(), here, error, false) ||
        !ParseVector(*twist, "linear_mps", &cmd.twist().linear_mps(), here, error, false)) {
      return std::nullopt;
    }
  } else if (enable) {
    *error = where + ": an enabled command needs 'twist'";
    return std::nullopt;
  }
  cmd.vehicle_id(vehicle_id);
  cmd.operator_id(operator_id);
  cmd.seq(seq);
  cmd.stamp_ns(stamp_ns);
  cmd.enable(enable);
  return PublishSample{cmd};
}

std::optional<PublishSample> EstopFromJson(const json& j, const ConvertContext& context, std::string* error) {
  const std::string where = "EmergencyStop";
  if (!OnlyKeys(j, {"vehicle_id", "stamp_ns", "seq", "operator_id", "engaged", "reason"}, where, error)) {
    return std::nullopt;
  }
  rover::msg::EmergencyStop estop;
  std::string vehicle_id;
  std::string operator_id = context.default_operator_id;
  std::string reason;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = context.now_ns;
  bool engaged = false;
  if (!GetString(j, "vehicle_id", &vehicle_id, where, error, true) ||
      !GetString(j, "operator_id", &operator_id, where, error, false) ||
      !GetString(j, "reason", &reason, where, error, false) ||
      !GetUnsigned(j, "seq", &seq, where, error, true) ||
      !GetSigned(j, "stamp_ns", &stamp_ns, where, error) || !GetBool(j, "engaged", &engaged, where, error)) {
    return std::nullopt;
  }
  estop.vehicle_id(vehicle_id);
  estop.operator_id(operator_id);
  estop.reason(reason);
  estop.seq(seq);
  estop.stamp_ns(stamp_ns);
  estop.engaged(engaged);
  return PublishSample{estop};
}

bool Finite(const geometry_msgs::msg::dds_::Vector3_& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}
bool Finite(const rover::msg::Vector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// CDR with its 4-byte encapsulation header, as DDS carries it and as Foxglove's
// Publish panel produces for a cdr channel.
template <class T>
std::optional<T> FromCdr(const std::byte* data, std::size_t size, std::string* error) {
  if (size < 4) {
    *error = "cdr message shorter than its 4-byte encapsulation header";
    return std::nullopt;
  }
  const auto kind = std::to_integer<std::uint8_t>(data[1]);
  if (std::to_integer<std::uint8_t>(data[0]) != 0 || kind > 1) {
    *error = "cdr message: unsupported encapsulation (plain CDR, big or little endian, expected)";
    return std::nullopt;
  }
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<std::byte*>(data)), size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  T value;
  try {
    cdr.read_encapsulation();
    value.deserialize(cdr);
  } catch (const std::exception& e) {
    *error = std::string("cdr message does not decode: ") + e.what();
    return std::nullopt;
  }
  return value;
}

}  // namespace

const std::vector<std::string>& PublishableTopics() {
  static const std::vector<std::string> kTopics = {std::string(topics::kCmdVel.name),
                                                   std::string(topics::kRoverCmd.name),
                                                   std::string(topics::kEstop.name)};
  return kTopics;
}

bool IsPublishable(std::string_view topic) {
  for (const auto& t : PublishableTopics()) {
    if (t == topic) return true;
  }
  return false;
}

std::optional<PublishSample> ConvertClientMessage(std::string_view topic, std::string_view encoding,
                                                  const std::byte* data, std::size_t size,
                                                  const ConvertContext& context, std::string* error) {
  if (!IsPublishable(topic)) {
    *error = "topic " + std::string(topic) + " cannot be published by clients";
    return std::nullopt;
  }
  std::optional<PublishSample> sample;
  if (encoding == "json") {
    const auto* text = reinterpret_cast<const char*>(data);
    json j = json::parse(text, text + size, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) {
      *error = "invalid JSON";
      return std::nullopt;
    }
    if (!j.is_object()) {
      *error = "the message must be a JSON object";
      return std::nullopt;
    }
    if (topic == topics::kCmdVel.name) return TwistFromJson(j, error);
    if (topic == topics::kRoverCmd.name) return CommandFromJson(j, context, error);
    return EstopFromJson(j, context, error);
  }
  if (encoding != "cdr") {
    *error = "unsupported encoding '" + std::string(encoding).substr(0, 32) + "' (json or cdr)";
    return std::nullopt;
  }
  if (topic == topics::kCmdVel.name) {
    auto twist = FromCdr<geometry_msgs::msg::dds_::Twist_>(data, size, error);
    if (!twist) return std::nullopt;
    if (!Finite(twist->linear()) || !Finite(twist->angular())) {
      *error = "Twist: non-finite value";
      return std::nullopt;
    }
    return PublishSample{*twist};
  }
  if (topic == topics::kRoverCmd.name) {
    auto cmd = FromCdr<rover::msg::BodyTwistCommand>(data, size, error);
    if (!cmd) return std::nullopt;
    if (!Finite(cmd->twist().linear_mps()) || !Finite(cmd->twist().angular_radps())) {
      *error = "BodyTwistCommand: non-finite value";
      return std::nullopt;
    }
    return PublishSample{*cmd};
  }
  auto estop = FromCdr<rover::msg::EmergencyStop>(data, size, error);
  if (!estop) return std::nullopt;
  return PublishSample{*estop};
}

}  // namespace rover::live
