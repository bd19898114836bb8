#include "rover/live/client_publish.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <exception>
#include <initializer_list>
#include <limits>
#include <utility>

#include "rover/dds/cdr.hpp"
#include "rover/idl/topics.hpp"

namespace rover::live {
namespace {

using nlohmann::json;

Status Invalid(std::string message) { return Status(StatusCode::kInvalidArgument, std::move(message)); }

// Every key of `object` must be one of `allowed` (a misspelt field is an error, not a
// silently ignored zero).
Status OnlyKeys(const json& object, std::initializer_list<const char*> allowed, const std::string& where) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    for (const char* name : allowed) known = known || it.key() == name;
    if (!known) return Invalid(where + ": unknown field '" + it.key().substr(0, 64) + "'");
  }
  return Status::Ok();
}

Status FiniteNumber(const json& object, const char* key, double* out, const std::string& where,
                    bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (!required) return Status::Ok();
    return Invalid(where + ": missing field '" + key + "'");
  }
  if (!it->is_number()) return Invalid(where + "." + key + " must be a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) return Invalid(where + "." + key + " is not finite");
  *out = v;
  return Status::Ok();
}

// {"x":..,"y":..,"z":..}; missing components are 0 (Foxglove's Publish panel
// templates may leave them out), anything else is checked.
template <class Vec>
Status ParseVector(const json& parent, const char* key, Vec* out, const std::string& where, bool required) {
  const auto it = parent.find(key);
  const std::string here = where + "." + key;
  if (it == parent.end()) {
    if (!required) return Status::Ok();
    return Invalid(where + ": missing field '" + key + "'");
  }
  if (!it->is_object()) return Invalid(here + " must be an object {x, y, z}");
  ROVER_RETURN_IF_ERROR(OnlyKeys(*it, {"x", "y", "z"}, here));
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  ROVER_RETURN_IF_ERROR(FiniteNumber(*it, "x", &x, here, false));
  ROVER_RETURN_IF_ERROR(FiniteNumber(*it, "y", &y, here, false));
  ROVER_RETURN_IF_ERROR(FiniteNumber(*it, "z", &z, here, false));
  out->x(x);
  out->y(y);
  out->z(z);
  return Status::Ok();
}

Status GetString(const json& object, const char* key, std::string* out, const std::string& where,
                 bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (required) return Invalid(where + ": missing field '" + key + "'");
    return Status::Ok();
  }
  if (!it->is_string()) return Invalid(where + "." + key + " must be a string");
  *out = it->get<std::string>();
  return Status::Ok();
}

Status GetBool(const json& object, const char* key, bool* out, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_boolean()) {
    return Invalid(where + ": '" + key + "' must be given as true or false");
  }
  *out = it->get<bool>();
  return Status::Ok();
}

Status GetUnsigned(const json& object, const char* key, std::uint64_t* out, const std::string& where,
                   bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (required) return Invalid(where + ": missing field '" + key + "'");
    return Status::Ok();
  }
  if (!it->is_number_unsigned()) return Invalid(where + "." + key + " must be a non-negative integer");
  *out = it->get<std::uint64_t>();
  return Status::Ok();
}

Status GetSigned(const json& object, const char* key, std::int64_t* out, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) return Status::Ok();
  if (!it->is_number_integer() ||
      (it->is_number_unsigned() &&
       it->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))) {
    return Invalid(where + "." + key + " must be an integer");
  }
  *out = it->get<std::int64_t>();
  return Status::Ok();
}

Result<PublishSample> TwistFromJson(const json& j) {
  const std::string where = "Twist";
  ROVER_RETURN_IF_ERROR(OnlyKeys(j, {"linear", "angular"}, where));
  if (!j.contains("linear") && !j.contains("angular"))
    return Invalid("Twist: needs 'linear' and/or 'angular'");
  geometry_msgs::msg::dds_::Twist_ twist;
  ROVER_RETURN_IF_ERROR(ParseVector(j, "linear", &twist.linear(), where, false));
  ROVER_RETURN_IF_ERROR(ParseVector(j, "angular", &twist.angular(), where, false));
  return PublishSample{twist};
}

Result<PublishSample> CommandFromJson(const json& j, const ConvertContext& context) {
  const std::string where = "BodyTwistCommand";
  ROVER_RETURN_IF_ERROR(
      OnlyKeys(j, {"vehicle_id", "stamp_ns", "seq", "operator_id", "twist", "enable"}, where));
  rover::msg::BodyTwistCommand cmd;
  std::string vehicle_id;
  std::string operator_id = context.default_operator_id;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = context.now_ns;
  bool enable = false;
  ROVER_RETURN_IF_ERROR(GetString(j, "vehicle_id", &vehicle_id, where, true));
  ROVER_RETURN_IF_ERROR(GetString(j, "operator_id", &operator_id, where, false));
  ROVER_RETURN_IF_ERROR(GetUnsigned(j, "seq", &seq, where, true));
  ROVER_RETURN_IF_ERROR(GetSigned(j, "stamp_ns", &stamp_ns, where));
  ROVER_RETURN_IF_ERROR(GetBool(j, "enable", &enable, where));
  const auto twist = j.find("twist");
  if (twist != j.end()) {
    if (!twist->is_object()) return Invalid(where + ".twist must be an object");
    const std::string here = where + ".twist";
    ROVER_RETURN_IF_ERROR(OnlyKeys(*twist, {"angular_radps", "linear_mps"}, here));
    ROVER_RETURN_IF_ERROR(ParseVector(*twist, "angular_radps", &cmd.twist().angular_radps(), here, false));
    ROVER_RETURN_IF_ERROR(ParseVector(*twist, "linear_mps", &cmd.twist().linear_mps(), here, false));
  } else if (enable) {
    return Invalid(where + ": an enabled command needs 'twist'");
  }
  cmd.vehicle_id(vehicle_id);
  cmd.operator_id(operator_id);
  cmd.seq(seq);
  cmd.stamp_ns(stamp_ns);
  cmd.enable(enable);
  return PublishSample{cmd};
}

Result<PublishSample> EstopFromJson(const json& j, const ConvertContext& context) {
  const std::string where = "EmergencyStop";
  ROVER_RETURN_IF_ERROR(
      OnlyKeys(j, {"vehicle_id", "stamp_ns", "seq", "operator_id", "engaged", "reason"}, where));
  rover::msg::EmergencyStop estop;
  std::string vehicle_id;
  std::string operator_id = context.default_operator_id;
  std::string reason;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = context.now_ns;
  bool engaged = false;
  ROVER_RETURN_IF_ERROR(GetString(j, "vehicle_id", &vehicle_id, where, true));
  ROVER_RETURN_IF_ERROR(GetString(j, "operator_id", &operator_id, where, false));
  ROVER_RETURN_IF_ERROR(GetString(j, "reason", &reason, where, false));
  ROVER_RETURN_IF_ERROR(GetUnsigned(j, "seq", &seq, where, true));
  ROVER_RETURN_IF_ERROR(GetSigned(j, "stamp_ns", &stamp_ns, where));
  ROVER_RETURN_IF_ERROR(GetBool(j, "engaged", &engaged, where));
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

Result<PublishSample> ConvertClientMessage(std::string_view topic, std::string_view encoding,
                                           const std::byte* data, std::size_t size,
                                           const ConvertContext& context) {
  if (!IsPublishable(topic)) {
    return Status(StatusCode::kPermissionDenied,
                  "topic " + std::string(topic) + " cannot be published by clients");
  }
  if (encoding == "json") {
    const auto* text = reinterpret_cast<const char*>(data);
    json j = json::parse(text, text + size, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return Status(StatusCode::kParseError, "invalid JSON");
    if (!j.is_object()) return Invalid("the message must be a JSON object");
    if (topic == topics::kCmdVel.name) return TwistFromJson(j);
    if (topic == topics::kRoverCmd.name) return CommandFromJson(j, context);
    return EstopFromJson(j, context);
  }
  if (encoding != "cdr") {
    return Status(StatusCode::kUnsupported,
                  "unsupported encoding '" + std::string(encoding).substr(0, 32) + "' (json or cdr)");
  }
  if (topic == topics::kCmdVel.name) {
    ROVER_ASSIGN_OR_RETURN(const auto twist, dds::FromCdr<geometry_msgs::msg::dds_::Twist_>(data, size));
    if (!Finite(twist.linear()) || !Finite(twist.angular())) return Invalid("Twist: non-finite value");
    return PublishSample{twist};
  }
  if (topic == topics::kRoverCmd.name) {
    ROVER_ASSIGN_OR_RETURN(const auto cmd, dds::FromCdr<rover::msg::BodyTwistCommand>(data, size));
    if (!Finite(cmd.twist().linear_mps()) || !Finite(cmd.twist().angular_radps())) {
      return Invalid("BodyTwistCommand: non-finite value");
    }
    return PublishSample{cmd};
  }
  ROVER_ASSIGN_OR_RETURN(const auto estop, dds::FromCdr<rover::msg::EmergencyStop>(data, size));
  return PublishSample{estop};
}

}  // namespace rover::live
