#include "rover/record/ros2_profile.hpp"

#include <cctype>
#include <map>
#include <set>
#include <vector>

#include "rover/idl/schemas.hpp"
#include "rover/idl/topics.hpp"

namespace rover::record {
using topics::Durability;
using topics::Reliability;
namespace {

std::vector<std::string> SplitScoped(std::string_view name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = name.find("::", start);
    parts.emplace_back(
        name.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) break;
    start = at + 2;
  }
  return parts;
}

// The ROS package and type name of a DDS scoped type name.
struct RosName {
  std::string package;
  std::string name;
};

RosName RosNameOf(std::string_view dds_type) {
  std::string type(dds_type);
  if (type.rfind("::", 0) == 0) type.erase(0, 2);
  std::vector<std::string> parts = SplitScoped(type);
  RosName out;
  bool mangled = false;
  std::vector<std::string> kept;
  for (const std::string& p : parts) {
    if (p == "dds_") {
      mangled = true;
    } else {
      kept.push_back(p);
    }
  }
  out.name = kept.empty() ? type : kept.back();
  if (mangled && !out.name.empty() && out.name.back() == '_') out.name.pop_back();
  if (mangled && kept.size() > 1) {
    // ROS 2's own naming, wherever it is defined: the package is the first module
    // ("tf2_msgs::msg::dds_::TFMessage_" -> tf2_msgs), whichever IDL file holds it.
    out.package = kept.front();
  } else if (const auto schema = idl::SchemaForType(type)) {
    // A contract type of roverlink's own: the package is the IDL file that defines it
    // ("rover::msg::VehicleState" in rover_msgs.idl -> rover_msgs).
    const std::string& file = schema->file_name;
    const std::size_t slash = file.find_last_of('/');
    const std::string base = slash == std::string::npos ? file : file.substr(slash + 1);
    out.package = base.substr(0, base.find('.'));
  } else {
    out.package = kept.size() > 1 ? kept.front() : std::string("unknown_msgs");
  }
  return out;
}

// One struct or enum of an IDL file, as text, with its DDS scoped name.
struct Definition {
  std::string scoped_name;
  std::string keyword;  // "struct" | "enum"
  std::string text;     // from the keyword through the closing "}" (no ';')
};

bool IsIdent(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// Comments out: they may hold braces and names, and ROS tools do not need them.
std::string StripComments(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "//") == 0) {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (text.compare(i, 2, "/*") == 0) {
      const std::size_t end = text.find("*/", i + 2);
      i = end == std::string_view::npos ? text.size() : end + 2;
      out += ' ';
    } else {
      out += text[i++];
    }
  }
  return out;
}

std::vector<Definition> SplitDefinitions(std::string_view idl_text) {
  const std::string text = StripComments(idl_text);
  std::vector<Definition> out;
  std::vector<std::string> modules;
  std::size_t i = 0;
  auto word_at = [&](std::size_t at, std::string& word) {
    std::size_t k = at;
    while (k < text.size() && IsIdent(text[k])) ++k;
    word = text.substr(at, k - at);
    return k;
  };
  auto skip_space = [&](std::size_t at) {
    while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at])) != 0) ++at;
    return at;
  };
  while (i < text.size()) {
    if (!IsIdent(text[i]) || (i > 0 && IsIdent(text[i - 1]))) {
      if (text[i] == '}' && !modules.empty()) modules.pop_back();  // a module's end
      ++i;
      continue;
    }
    std::string word;
    const std::size_t after = word_at(i, word);
    if (word == "module") {
      std::string name;
      const std::size_t name_end = word_at(skip_space(after), name);
      const std::size_t brace = skip_space(name_end);
      if (brace < text.size() && text[brace] == '{') {
        modules.push_back(name);
        i = brace + 1;
        continue;
      }
    } else if (word == "struct" || word == "enum") {
      std::string name;
      const std::size_t name_end = word_at(skip_space(after), name);
      const std::size_t brace = skip_space(name_end);
      if (brace < text.size() && text[brace] == '{') {
        int depth = 0;
        std::size_t k = brace;
        for (; k < text.size(); ++k) {
          if (text[k] == '{') ++depth;
          if (text[k] == '}' && --depth == 0) break;
        }
        std::string scoped;
        for (const std::string& m : modules) scoped += m + "::";
        out.push_back({scoped + name, word, text.substr(i, k + 1 - i)});
        i = k + 1;
        continue;
      }
    }
    i = after;
  }
  return out;
}

// Every definition of the contract by DDS scoped name (structs and enums).
const std::map<std::string, Definition>& ContractDefinitions() {
  static const std::map<std::string, Definition> kDefinitions = [] {
    std::map<std::string, Definition> out;
    for (std::size_t f = 0; f < idl::detail::kEmbeddedIdlCount; ++f) {
      for (Definition& d : SplitDefinitions(idl::detail::kEmbeddedIdl[f].text)) {
        std::string key = d.scoped_name;
        out.emplace(std::move(key), std::move(d));
      }
    }
    return out;
  }();
  return kDefinitions;
}

// The ROS package of a contract definition (enums are not in SchemaForType).
std::string PackageOf(const std::string& scoped_name) {
  if (const auto schema = idl::SchemaForType(scoped_name)) return RosNameOf(scoped_name).package;
  // An enum: the package of any struct in the same modules.
  const std::string scope = scoped_name.substr(0, scoped_name.rfind("::") + 2);
  for (const std::string& t : idl::KnownTypeNames()) {
    if (t.rfind(scope, 0) == 0) return RosNameOf(t).package;
  }
  return RosNameOf(scoped_name).package;
}

RosName RosNameOfDefinition(const std::string& scoped_name) {
  RosName n = RosNameOf(scoped_name);
  n.package = PackageOf(scoped_name);
  return n;
}

// The definition's text with scoped references and its own name in ROS naming; the
// contract types it refers to go into *deps (in order of first use).
std::string ToRosText(const Definition& d, std::vector<std::string>* deps) {
  const auto& all = ContractDefinitions();
  std::string out;
  const std::string& t = d.text;
  for (std::size_t i = 0; i < t.size();) {
    if (!IsIdent(t[i]) || (i > 0 && IsIdent(t[i - 1]))) {
      out += t[i++];
      continue;
    }
    // A (possibly scoped) name.
    std::size_t k = i;
    while (k < t.size() && (IsIdent(t[k]) || t.compare(k, 2, "::") == 0))
      k += t.compare(k, 2, "::") == 0 ? 2 : 1;
    const std::string name = t.substr(i, k - i);
    if (name.find("::") != std::string::npos && all.count(name) > 0) {
      const RosName r = RosNameOfDefinition(name);
      out += r.package + "::msg::" + r.name;
      if (deps != nullptr) deps->push_back(name);
    } else {
      out += name;
    }
    i = k;
  }
  // Its own name: "struct Twist_ {" -> "struct Twist {".
  const RosName self = RosNameOfDefinition(d.scoped_name);
  const std::string own = SplitScoped(d.scoped_name).back();
  const std::size_t at = out.find(d.keyword + " " + own);
  if (at != std::string::npos) out.replace(at + d.keyword.size() + 1, own.size(), self.name);
  return out;
}

// Wraps one definition in its package's modules, re-indented, without blank lines.
std::string Wrap(const std::string& package, const std::string& body) {
  std::string indented;
  std::size_t start = 0;
  bool first = true;
  while (start < body.size()) {
    const std::size_t end = body.find('\n', start);
    const std::string line = body.substr(start, end == std::string::npos ? std::string::npos : end - start);
    start = end == std::string::npos ? body.size() : end + 1;
    const std::size_t a = line.find_first_not_of(" \t");
    if (a == std::string::npos) continue;
    const std::size_t b = line.find_last_not_of(" \t\r");
    const std::string text = line.substr(a, b - a + 1);
    indented += (first || text[0] == '}' ? "    " : "      ") + text + "\n";
    first = false;
  }
  return "module " + package + " {\n  module msg {\n" + indented + "  };\n};\n";
}

std::string Trim(std::string_view s) {
  const std::size_t a = s.find_first_not_of(" \t\r\"'");
  if (a == std::string_view::npos) return {};
  const std::size_t b = s.find_last_not_of(" \t\r\"'");
  return std::string(s.substr(a, b - a + 1));
}

}  // namespace

std::string Ros2TopicName(std::string_view dds_topic) {
  const std::string_view ros = topics::RosName(dds_topic);
  if (ros.size() != dds_topic.size()) return std::string(ros);
  return dds_topic.rfind('/', 0) == 0 ? std::string(dds_topic) : "/" + std::string(dds_topic);
}

std::string DdsTopicName(std::string_view ros2_topic) {
  if (ros2_topic.rfind('/', 0) == 0) return "rt" + std::string(ros2_topic);
  return std::string(ros2_topic);
}

std::string Ros2TypeName(std::string_view dds_type) {
  const RosName n = RosNameOf(dds_type);
  return n.package + "/msg/" + n.name;
}

std::optional<std::string> DdsTypeName(std::string_view ros2_type) {
  const std::size_t a = ros2_type.find('/');
  const std::size_t b = ros2_type.rfind('/');
  if (a == std::string_view::npos || a == b || ros2_type.substr(a, b - a + 1) != "/msg/") return std::nullopt;
  for (const std::string& t : idl::KnownTypeNames()) {
    if (Ros2TypeName(t) == ros2_type) return t;
  }
  return std::string(ros2_type.substr(0, a)) + "::msg::dds_::" + std::string(ros2_type.substr(b + 1)) + "_";
}

std::optional<std::string> Ros2IdlSchema(std::string_view dds_type) {
  std::string type(dds_type);
  if (type.rfind("::", 0) == 0) type.erase(0, 2);
  const auto& all = ContractDefinitions();
  const auto root = all.find(type);
  if (root == all.end() || root->second.keyword != "struct") return std::nullopt;
  // The root, then each dependency once, in order of first use (breadth first).
  std::vector<std::string> order = {type};
  std::set<std::string> seen = {type};
  std::map<std::string, std::string> texts;
  for (std::size_t i = 0; i < order.size(); ++i) {
    std::vector<std::string> deps;
    texts[order[i]] = ToRosText(all.at(order[i]), &deps);
    for (const std::string& d : deps) {
      if (seen.insert(d).second) order.push_back(d);
    }
  }
  std::string out;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const RosName r = RosNameOfDefinition(order[i]);
    if (i > 0) out += "\n" + std::string(80, '=') + "\nIDL: " + r.package + "/msg/" + r.name + "\n";
    out += Wrap(r.package, texts[order[i]] + ";");
  }
  return out;
}

std::string OfferedQosProfilesYaml(const TopicQos& qos) {
  // rmw enums: reliability 1 reliable / 2 best effort; durability 1 transient local /
  // 2 volatile (transient and persistent have no rmw value: offered as transient local).
  const int reliability = qos.reliability == Reliability::kReliable ? 1 : 2;
  const int durability = qos.durability == Durability::kVolatile ? 2 : 1;
  const std::string infinite = "\n    sec: 2147483647\n    nsec: 4294967295";
  return "- history: 3\n  depth: 0\n  reliability: " + std::to_string(reliability) +
         "\n  durability: " + std::to_string(durability) + "\n  deadline:" + infinite +
         "\n  lifespan:" + infinite + "\n  liveliness: 1\n  liveliness_lease_duration:" + infinite +
         "\n  avoid_ros_namespace_conventions: false";
}

Result<TopicQos> ParseOfferedQosProfiles(std::string_view yaml) {
  TopicQos qos;
  bool in_first = false;
  bool have_reliability = false;
  bool have_durability = false;
  std::size_t start = 0;
  while (start <= yaml.size()) {
    const std::size_t end = yaml.find('\n', start);
    std::string_view line =
        yaml.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    start = end == std::string_view::npos ? yaml.size() + 1 : end + 1;
    const std::size_t dash = line.find_first_not_of(' ');
    if (dash != std::string_view::npos && line[dash] == '-') {
      if (in_first) break;  // the second publisher's profile: the first one decides
      in_first = true;
      line = line.substr(dash + 1);
    }
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string key = Trim(line.substr(0, colon));
    const std::string value = Trim(line.substr(colon + 1));
    if (key == "reliability") {
      if (value == "1" || value == "reliable" || value == "0" || value == "system_default") {
        qos.reliability = Reliability::kReliable;
      } else if (value == "2" || value == "best_effort") {
        qos.reliability = Reliability::kBestEffort;
      } else {
        return Status(StatusCode::kParseError, "unknown reliability '" + value + "' in offered_qos_profiles");
      }
      have_reliability = true;
    } else if (key == "durability") {
      if (value == "1" || value == "transient_local") {
        qos.durability = Durability::kTransientLocal;
      } else if (value == "2" || value == "volatile" || value == "0" || value == "system_default") {
        qos.durability = Durability::kVolatile;
      } else {
        return Status(StatusCode::kParseError, "unknown durability '" + value + "' in offered_qos_profiles");
      }
      have_durability = true;
    }
  }
  if (!have_reliability || !have_durability) {
    return Status(StatusCode::kParseError, "offered_qos_profiles has no reliability or durability");
  }
  return qos;
}

Result<TopicQos> RecordedQos(const std::string& topic, const std::map<std::string, std::string>& metadata) {
  const auto offered = metadata.find(std::string(kOfferedQosKey));
  if (offered != metadata.end()) {
    auto qos = ParseOfferedQosProfiles(offered->second);
    if (!qos.ok()) return Annotate(qos.status(), topic);
    return qos;
  }
  ROVER_ASSIGN_OR_RETURN(const TopicDescription description, FromMetadata(topic, metadata));
  return description.qos;
}

}  // namespace rover::record
