#pragma once
// The topic QoS as MCAP channel metadata, so `play` can publish with what was
// recorded. Keys: "reliability" (reliable | best_effort), "durability" (volatile |
// transient_local | transient | persistent), "type_name" (the DDS type name) and
// "topic_kind" (keyed | no_key). Pure, no DDS.
#include <map>
#include <string>

#include "rover/common/status.hpp"
#include "rover/idl/topics.hpp"

namespace rover::record {

/// The part of a topic's QoS a recording keeps, in the stack's QoS vocabulary
/// (topics::Reliability / Durability; rover::dds maps it to Fast DDS).
struct TopicQos {
  topics::Reliability reliability = topics::Reliability::kReliable;
  topics::Durability durability = topics::Durability::kVolatile;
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

/// The metadata values ("reliable", "transient_local", ...).
[[nodiscard]] const char* ReliabilityName(topics::Reliability reliability);
[[nodiscard]] const char* DurabilityName(topics::Durability durability);

/// The MCAP schema name of a DDS type name: without a leading "::".
[[nodiscard]] std::string SchemaNameOf(const std::string& type_name);

}  // namespace rover::record
