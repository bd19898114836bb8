// The keystore's security documents: the rules of each role, the governance and
// permissions XML they go into, the grant check of VerifyEnclave, and the UTC dates of
// the documents' validity windows.
#include "keystore_xml.hpp"

#include <cctype>
#include <ctime>
#include <sstream>

#include "rover/security/keystore.hpp"

namespace rover::security {

namespace {

/// The text between <tag> and </tag> from `from`; npos-safe.
std::string Element(const std::string& xml, const std::string& tag, std::size_t from = 0) {
  const std::string open = "<" + tag + ">";
  const auto a = xml.find(open, from);
  if (a == std::string::npos) return "";
  const auto b = xml.find("</" + tag + ">", a);
  if (b == std::string::npos) return "";
  return xml.substr(a + open.size(), b - a - open.size());
}

/// An RFC 2253 name without optional spaces, lower case: what "the same subject" means.
std::string CanonicalName(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (std::isspace(static_cast<unsigned char>(c)) != 0) continue;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out.push_back(c);
    }
  }
  return out;
}

}  // namespace

std::string GrantProblem(const std::string& permissions_xml, const std::string& subject, int64_t now_unix_s) {
  std::size_t at = 0;
  while ((at = permissions_xml.find("<grant", at)) != std::string::npos) {
    const auto end = permissions_xml.find("</grant>", at);
    if (end == std::string::npos) break;
    const std::string grant = permissions_xml.substr(at, end - at);
    at = end;
    if (CanonicalName(Element(grant, "subject_name")) != CanonicalName(subject)) continue;
    const auto parsed_before = ParseUtc(Element(grant, "not_before"));
    const auto parsed_after = ParseUtc(Element(grant, "not_after"));
    const int64_t not_before = parsed_before.ok() ? *parsed_before : 0;
    const int64_t not_after = parsed_after.ok() ? *parsed_after : 0;
    if (!parsed_before.ok() || !parsed_after.ok()) {
      return "grant for " + subject + " has no readable validity dates";
    }
    if (now_unix_s < not_before)
      return "grant for " + subject + " not valid before " + FormatUtc(not_before) + " UTC";
    if (now_unix_s > not_after)
      return "grant for " + subject + " expired on " + FormatUtc(not_after) + " UTC";
    return "";
  }
  return "no grant for the certificate's subject " + subject;
}

Result<Rules> RoleRules(const std::string& role) {
  Rules out;
  Rules* const rules = &out;
  // Wire names (rt/...): DDS Security matches the DDS topic name, not the ROS name.
  // The vehicle's ROS 2 standard outputs (docs/ROS2.md) are views too.
  const std::vector<std::string> ros2_outputs = {"rt/odom",         "rt/tf",          "rt/tf_static",
                                                 "rt/joint_states", "rt/diagnostics", "rt/robot_description"};
  std::vector<std::string> views = {"rt/rover/state", "rt/rover/description", "rt/rover/diagnostics",
                                    "rt/rover/dashboard/*", "rt/rover/sim/truth"};
  views.insert(views.end(), ros2_outputs.begin(), ros2_outputs.end());
  if (role == "operator") {
    rules->publish = {"rt/rover/cmd", "rt/cmd_vel", "rt/rover/estop", "rt/rover/dashboard/*",
                      "rt/rover/bridge/snapshot"};
    rules->subscribe = views;
  } else if (role == "vehicle") {
    rules->publish = {"rt/rover/state", "rt/rover/description", "rt/rover/diagnostics", "rt/rover/wheel_cmd",
                      "rt/rover/sim/truth"};
    rules->publish.insert(rules->publish.end(), ros2_outputs.begin(), ros2_outputs.end());
    rules->subscribe = {"rt/rover/cmd", "rt/cmd_vel", "rt/rover/estop", "rt/rover/sensors"};
  } else if (role == "plant") {
    // A real drive/sensor driver on the plant topics.
    rules->publish = {"rt/rover/sensors"};
    rules->subscribe = {"rt/rover/wheel_cmd"};
  } else if (role == "recorder") {
    rules->publish = {};
    rules->subscribe = {"*"};
  } else if (role == "live") {
    // rover-bridge live (Foxglove WebSocket server): reads everything, publishes its
    // 3D scene and its own health. Letting its WebSocket clients drive is a decision
    // to make explicitly (--publish rt/cmd_vel ...): it turns every client into an operator.
    rules->publish = {"rt/rover/scene/*", "rt/rover/bridge/*"};
    rules->subscribe = {"*"};
  } else if (role == "player") {
    rules->publish = {"*"};
    rules->subscribe = {};
  } else if (role == "monitor") {
    // Read-only: dashboards and tests that watch the vehicle.
    rules->publish = {};
    rules->subscribe = views;
  } else {
    std::string known;
    for (const auto& name : RoleNames()) {
      if (!known.empty()) known += ", ";
      known += name;
    }
    return Status(StatusCode::kInvalidArgument, "unknown role '" + role + "' (" + known + ")");
  }
  return out;
}

std::vector<std::string> RoleNames() {
  return {"operator", "vehicle", "plant", "recorder", "live", "player", "monitor"};
}

std::string GovernanceXml(int domain_min, int domain_max) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n"
       "      <domains><id_range><min>"
    << domain_min << "</min><max>" << domain_max
    << "</max></id_range></domains>\n"
       "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
       "      <topic_access_rules>\n";
  // rt/rover/* and rt/cmd_vel by name (the commands and the state), then every
  // other topic alike: a topic that matches no rule could not be created at all.
  for (const char* expression : {"rt/rover/*", "rt/cmd_vel", "*"}) {
    x << "        <topic_rule>\n"
         "          <topic_expression>"
      << expression
      << "</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n";
  }
  x << "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x.str();
}

std::string PermissionsXml(const std::string& grant_name, const std::string& subject, const Rules& rules,
                           const Validity& validity, int domain_min, int domain_max) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n"
       "    <grant name=\""
    << XmlEscape(grant_name)
    << "\">\n"
       "      <subject_name>"
    << XmlEscape(subject)
    << "</subject_name>\n"
       "      <validity>\n"
       "        <not_before>"
    << FormatUtc(validity.not_before_unix_s)
    << "</not_before>\n"
       "        <not_after>"
    << FormatUtc(validity.not_after_unix_s)
    << "</not_after>\n"
       "      </validity>\n";
  if (!rules.publish.empty() || !rules.subscribe.empty()) {
    x << "      <allow_rule>\n"
         "        <domains><id_range><min>"
      << domain_min << "</min><max>" << domain_max << "</max></id_range></domains>\n";
    if (!rules.publish.empty()) {
      x << "        <publish>\n          <topics>\n";
      for (const auto& t : rules.publish) x << "            <topic>" << XmlEscape(t) << "</topic>\n";
      x << "          </topics>\n        </publish>\n";
    }
    if (!rules.subscribe.empty()) {
      x << "        <subscribe>\n          <topics>\n";
      for (const auto& t : rules.subscribe) x << "            <topic>" << XmlEscape(t) << "</topic>\n";
      x << "          </topics>\n        </subscribe>\n";
    }
    x << "      </allow_rule>\n";
  }
  x << "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x.str();
}

std::string FormatUtc(int64_t unix_s) {
  const auto t = static_cast<time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  return buffer;
}

Result<int64_t> ParseUtc(const std::string& raw) {
  std::string text = raw;
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())) != 0) text.pop_back();
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())) != 0)
    text.erase(text.begin());
  if (!text.empty() && text.back() == 'Z') text.pop_back();
  std::tm tm{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  if (end == nullptr || *end != '\0') {
    return Status(StatusCode::kParseError, "'" + raw + "' is not YYYY-MM-DDTHH:MM:SS (UTC)");
  }
  return static_cast<int64_t>(timegm(&tm));
}

}  // namespace rover::security
