#pragma once
// The topic QoS as MCAP channel metadata, so `play` can publish with what was
// recorded. Keys: "reliability" (reliable | best_effort), "durability" (volatile |
// transient_local | transient | persistent), "type_name" (the DDS type name) and
// "topic_kind" (keyed | no_key). Pure, no DDS.
#include <map>
#include <string>

#include "rover/common/status.hpp"

namespace rover::record {

enum class Reliability { kReliable, kBestEffort };
enum class Durability { kVolatile, kTransientLocal, kTransient, kPersistent };

struct TopicQos {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
};

struct TopicDescription {
  std::string topic;
  std::string type_name;  ///< as discovered (no leading "::")
  bool keyed = false;
  TopicQos qos;
};

[[nodiscard]] std::map<std::string, std::string> ToMetadata(const TopicDescription& description);
/// Reads what ToMetadata wrote; missing keys take the defaults (reliable, volatile,
/// no_key); an unknown value is a kParseError naming the topic, the key and the value.
[[nodiscard]] Result<TopicDescription> FromMetadata(const std::string& topic,
                                                    const std::map<std::string, std::string>& metadata);

[[nodiscard]] const char* ReliabilityName(Reliability reliability);
[[nodiscard]] const char* DurabilityName(Durability durability);

/// The MCAP schema name of a DDS type name: without a leading "::".
[[nodiscard]] std::string SchemaNameOf(const std::string& type_name);

}  // namespace rover::record
