#include "rover/record/qos_metadata.hpp"

namespace rover::record {
using topics::Durability;
using topics::Reliability;

const char* ReliabilityName(Reliability reliability) {
  return reliability == Reliability::kReliable ? "reliable" : "best_effort";
}

const char* DurabilityName(Durability durability) {
  switch (durability) {
    case Durability::kVolatile: return "volatile";
    case Durability::kTransientLocal: return "transient_local";
    case Durability::kTransient: return "transient";
    case Durability::kPersistent: return "persistent";
  }
  return "volatile";
}

std::string SchemaNameOf(const std::string& type_name) {
  return type_name.rfind("::", 0) == 0 ? type_name.substr(2) : type_name;
}

std::map<std::string, std::string> ToMetadata(const TopicDescription& description) {
  return {{"reliability", ReliabilityName(description.qos.reliability)},
          {"durability", DurabilityName(description.qos.durability)},
          {"type_name", description.type_name},
          {"topic_kind", description.keyed ? "keyed" : "no_key"}};
}

Result<TopicDescription> FromMetadata(const std::string& topic,
                                      const std::map<std::string, std::string>& metadata) {
  TopicDescription out;
  out.topic = topic;
  const auto get = [&metadata](const char* key) -> std::string {
    const auto it = metadata.find(key);
    return it == metadata.end() ? std::string() : it->second;
  };
  const std::string reliability = get("reliability");
  if (reliability.empty() || reliability == "reliable") {
    out.qos.reliability = Reliability::kReliable;
  } else if (reliability == "best_effort") {
    out.qos.reliability = Reliability::kBestEffort;
  } else {
    return Status(StatusCode::kParseError,
                  topic + ": unknown reliability '" + reliability + "' in channel metadata");
  }
  const std::string durability = get("durability");
  if (durability.empty() || durability == "volatile") {
    out.qos.durability = Durability::kVolatile;
  } else if (durability == "transient_local") {
    out.qos.durability = Durability::kTransientLocal;
  } else if (durability == "transient") {
    out.qos.durability = Durability::kTransient;
  } else if (durability == "persistent") {
    out.qos.durability = Durability::kPersistent;
  } else {
    return Status(StatusCode::kParseError,
                  topic + ": unknown durability '" + durability + "' in channel metadata");
  }
  const std::string kind = get("topic_kind");
  if (kind.empty() || kind == "no_key") {
    out.keyed = false;
  } else if (kind == "keyed") {
    out.keyed = true;
  } else {
    return Status(StatusCode::kParseError, topic + ": unknown topic_kind '" + kind + "' in channel metadata");
  }
  out.type_name = get("type_name");
  return out;
}

}  // namespace rover::record
