// The keystore's security documents: the rules of each role, the governance and
// permissions XML they go into, the grant check of VerifyEnclave, and the UTC dates of
// the documents' validity windows.
#include "keystore_xml.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <ctime>
#include <limits>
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

namespace {

constexpr int64_t kNoDate = std::numeric_limits<int64_t>::min();

/// The <topic> entries of every <tag>...</tag> block of a rule (a rule may have several).
std::vector<std::string> Topics(const std::string& rule, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open_block = "<" + tag + ">";
  const std::string close_block = "</" + tag + ">";
  const std::string open = "<topic>";
  for (std::size_t from = rule.find(open_block); from != std::string::npos;
       from = rule.find(open_block, from + 1)) {
    const auto to = rule.find(close_block, from);
    if (to == std::string::npos) break;
    const std::string block = rule.substr(from, to - from);
    for (std::size_t at = block.find(open); at != std::string::npos; at = block.find(open, at + 1)) {
      const auto end = block.find("</topic>", at);
      if (end == std::string::npos) break;
      out.push_back(block.substr(at + open.size(), end - at - open.size()));
    }
  }
  return out;
}

/// The allow and deny rules of one <grant> body, in order.
std::vector<GrantRule> ParseRules(const std::string& grant) {
  std::vector<GrantRule> rules;
  std::size_t at = 0;
  while (true) {
    const auto allow = grant.find("<allow_rule>", at);
    const auto deny = grant.find("<deny_rule>", at);
    if (allow == std::string::npos && deny == std::string::npos) break;
    GrantRule rule;
    rule.allow = allow < deny;
    const std::string tag = rule.allow ? "allow_rule" : "deny_rule";
    const auto begin = rule.allow ? allow : deny;
    const auto end = grant.find("</" + tag + ">", begin);
    if (end == std::string::npos) break;
    const std::string body = grant.substr(begin, end - begin);
    rule.publish = Topics(body, "publish");
    rule.subscribe = Topics(body, "subscribe");
    rules.push_back(std::move(rule));
    at = end;
  }
  return rules;
}

// Fast DDS matches topic expressions with fnmatch (no flags): '*' spans '/'.
bool Decides(const std::vector<GrantRule>& rules, bool publish, const std::string& topic, bool* allowed) {
  for (const auto& rule : rules) {
    for (const auto& pattern : publish ? rule.publish : rule.subscribe) {
      if (::fnmatch(pattern.c_str(), topic.c_str(), 0) == 0) {
        *allowed = rule.allow;
        return true;
      }
    }
  }
  return false;
}

}  // namespace

bool Grant::MayPublish(const std::string& topic) const {
  bool allowed = default_allow;
  Decides(rules, true, topic, &allowed);
  return allowed;
}

bool Grant::MaySubscribe(const std::string& topic) const {
  bool allowed = default_allow;
  Decides(rules, false, topic, &allowed);
  return allowed;
}

std::optional<Grant> FindGrant(const std::string& permissions_xml, const std::string& subject) {
  std::size_t at = 0;
  while ((at = permissions_xml.find("<grant", at)) != std::string::npos) {
    const auto end = permissions_xml.find("</grant>", at);
    if (end == std::string::npos) break;
    const std::string body = permissions_xml.substr(at, end - at);
    at = end;
    if (CanonicalName(Element(body, "subject_name")) != CanonicalName(subject)) continue;
    Grant grant;
    grant.subject = subject;
    const auto before = ParseUtc(Element(body, "not_before"));
    const auto after = ParseUtc(Element(body, "not_after"));
    // Unreadable dates stay kNoDate (GrantProblem reports them).
    grant.validity = {before.ok() ? *before : kNoDate, after.ok() ? *after : kNoDate};
    grant.rules = ParseRules(body);
    std::string fallback = Element(body, "default");
    for (char& c : fallback) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    grant.default_allow = fallback.find("ALLOW") != std::string::npos;
    return grant;
  }
  return std::nullopt;
}

std::string GrantProblem(const std::string& permissions_xml, const std::string& subject, int64_t now_unix_s) {
  const auto grant = FindGrant(permissions_xml, subject);
  if (!grant) return "no grant for the certificate's subject " + subject;
  if (grant->validity.not_before_unix_s == kNoDate || grant->validity.not_after_unix_s == kNoDate) {
    return "grant for " + subject + " has no readable validity dates";
  }
  if (now_unix_s < grant->validity.not_before_unix_s)
    return "grant for " + subject + " not valid before " + FormatUtc(grant->validity.not_before_unix_s) +
           " UTC";
  if (now_unix_s > grant->validity.not_after_unix_s)
    return "grant for " + subject + " expired on " + FormatUtc(grant->validity.not_after_unix_s) + " UTC";
  return "";
}

std::vector<std::string> GuardedTopics() {
  return {"rt/rover/cmd", "rt/cmd_vel", "rt/rover/estop", "rt/rover/wheel_cmd", "rt/rover/sensors"};
}

Result<Rules> RoleRules(const std::string& role) {
  Rules out;
  Rules* const rules = &out;
  // Wire names (rt/...): DDS Security matches the DDS topic name, not the ROS name.
  // The vehicle's ROS 2 standard outputs (docs/ROS2.md) are views too.
  const std::vector<std::string> ros2_outputs = {"rt/odom",         "rt/tf",          "rt/tf_static",
                                                 "rt/joint_states", "rt/diagnostics", "rt/robot_description"};
  std::vector<std::string> views = {
      "rt/rover/state",       "rt/rover/state/decimated", "rt/rover/description", "rt/rover/diagnostics",
      "rt/rover/dashboard/*", "rt/rover/sim/truth",       "rt/rover/sim/terrain", "rt/rover/prediction"};
  views.insert(views.end(), ros2_outputs.begin(), ros2_outputs.end());
  if (role == "operator") {
    rules->publish = {"rt/rover/cmd", "rt/cmd_vel", "rt/rover/estop", "rt/rover/dashboard/*",
                      "rt/rover/bridge/snapshot"};
    rules->subscribe = views;
  } else if (role == "vehicle") {
    rules->publish = {"rt/rover/state",       "rt/rover/state/decimated", "rt/rover/description",
                      "rt/rover/diagnostics", "rt/rover/wheel_cmd",       "rt/rover/sim/truth",
                      "rt/rover/prediction"};
    rules->publish.insert(rules->publish.end(), ros2_outputs.begin(), ros2_outputs.end());
    rules->subscribe = {"rt/rover/cmd", "rt/cmd_vel", "rt/rover/estop", "rt/rover/sensors"};
  } else if (role == "plant") {
    // A real drive/sensor driver on the plant topics.
    rules->publish = {"rt/rover/sensors"};
    rules->subscribe = {"rt/rover/wheel_cmd"};
  } else if (role == "sim") {
    // rover-sim: a plant that also knows the truth and the course (for scoring only).
    rules->publish = {"rt/rover/sensors", "rt/rover/sim/truth", "rt/rover/sim/terrain"};
    rules->subscribe = {"rt/rover/wheel_cmd"};
  } else if (role == "recorder") {
    rules->publish = {};
    rules->subscribe = {"*"};
  } else if (role == "live") {
    // rover-bridge live (Foxglove WebSocket server): the views and the bridge's own
    // topics, its 3D scene and health out. A WebSocket client sees what this grant
    // reads; letting clients drive is a decision to make explicitly (--publish
    // rt/cmd_vel ...): it turns every client into an operator.
    rules->publish = {"rt/rover/scene/*", "rt/rover/bridge/live"};
    rules->subscribe = views;
    rules->subscribe.insert(rules->subscribe.end(), {"rt/rover/scene/*", "rt/rover/bridge/*"});
  } else if (role == "player") {
    // Replays the views; a player that feeds commands or sensors into a test rig is
    // asked for by name (--also-publish rt/rover/sensors ...).
    rules->publish = views;
    rules->publish.insert(rules->publish.end(), {"rt/rover/scene/*", "rt/rover/bridge/live"});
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
  return {"operator", "vehicle", "plant", "sim", "recorder", "live", "player", "monitor"};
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
  // Deny first: Fast DDS takes the first rule that matches.
  std::vector<std::string> denied;
  for (const auto& topic : GuardedTopics()) {
    if (std::find(rules.publish.begin(), rules.publish.end(), topic) == rules.publish.end())
      denied.push_back(topic);
  }
  if (!denied.empty()) {
    x << "      <deny_rule>\n"
         "        <domains><id_range><min>"
      << domain_min << "</min><max>" << domain_max
      << "</max></id_range></domains>\n"
         "        <publish>\n          <topics>\n";
    for (const auto& t : denied) x << "            <topic>" << XmlEscape(t) << "</topic>\n";
    x << "          </topics>\n        </publish>\n      </deny_rule>\n";
  }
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
