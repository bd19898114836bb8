#pragma once
// A Fast DDS TopicDataType that never (de)serializes: a sample is the whole
// SerializedPayload, 4-byte encapsulation header included, as a byte vector. It lives
// in the DDS layer next to the contract's generated types, because any endpoint may
// carry a type without knowing it: RawReader (rover/dds/raw_reader.hpp) takes payloads
// with it under a discovered type name (the endpoint matches by name and key kind), as
// the bridge's recorder does, and RawWriter (rover/dds/raw_writer.hpp) publishes them:
// the player's recorded bytes, a test's type the contract does not define.
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace rover::dds {

/// One raw sample: the CDR payload exactly as it was on the wire.
struct RawSample {
  std::vector<std::byte> bytes;
};

/// Raw type support. For keyed types the contract knows (rover::msg::* with @key)
/// getKey() deserializes a copy with the generated PubSubType to compute the real
/// instance key; for unknown keyed types see getKey().
class RawType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  /// type_name: the DDS type name as discovered ("rover::msg::VehicleState").
  /// keyed: the writer's topic kind (WITH_KEY); a mismatch and endpoints never match.
  RawType(const std::string& type_name, bool keyed);
  ~RawType() override;
  RawType(const RawType&) = delete;
  RawType& operator=(const RawType&) = delete;

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;

  /// True when the key is computed by the contract's generated type (exact).
  [[nodiscard]] bool has_typed_key() const { return typed_ != nullptr; }

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> typed_;  // nullptr if unknown / unkeyed
  std::mutex typed_mutex_;  // the generated getKey() writes a member key buffer
};

/// The generated type support of a type the contract defines, by DDS type name;
/// nullptr for unknown names.
[[nodiscard]] std::unique_ptr<eprosima::fastdds::dds::TopicDataType> MakeKnownTypeSupport(
    const std::string& type_name);

}  // namespace rover::dds
