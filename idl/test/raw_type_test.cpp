// The raw type support the bridge records and plays with (rover/dds/raw_type.hpp): every
// keyed topic of the contract gets its exact instance key, so a recorder's reader holds
// one instance per vehicle, not one per distinct sample (its instances are bounded).
#include "rover/dds/raw_type.hpp"

#include <gtest/gtest.h>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <string>

#include "rover/idl/schemas.hpp"
#include "rover/idl/topics.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::dds {
namespace {

// Whether the IDL text declares `full_name` ("rover::msg::X") with a @key member.
bool DeclaresKey(const std::string& idl_text, const std::string& full_name) {
  const std::string short_name = full_name.substr(full_name.rfind("::") + 2);
  const auto at = idl_text.find("struct " + short_name + " {");
  if (at == std::string::npos) return false;
  const auto end = idl_text.find("};", at);
  const auto key = idl_text.find("@key", at);
  return key != std::string::npos && key < end;
}

TEST(RawType, EveryKeyedTopicTypeHasItsGeneratedTypeSupport) {
  int keyed = 0;
  for (const auto& topic : topics::kTopics) {
    const std::string type_name(topic.type_name);
    const auto schema = idl::SchemaForType(type_name);
    ASSERT_TRUE(schema.has_value()) << type_name;
    if (!DeclaresKey(schema->text, type_name)) continue;
    ++keyed;
    const auto support = MakeKnownTypeSupport(type_name);
    ASSERT_NE(support, nullptr) << type_name << " is keyed but has no type support in known_types.cpp";
    EXPECT_TRUE(support->m_isGetKeyDefined) << type_name;
    EXPECT_TRUE(RawType(type_name, true).has_typed_key()) << type_name;
  }
  EXPECT_GE(keyed, 10);
}

RawSample Serialized(const msg::Prediction& p) {
  msg::PredictionPubSubType support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      support.getSerializedSizeProvider(const_cast<msg::Prediction*>(&p))());
  EXPECT_TRUE(support.serialize(const_cast<msg::Prediction*>(&p), &payload));
  RawSample raw;
  raw.bytes.resize(payload.length);
  std::memcpy(raw.bytes.data(), payload.data, payload.length);
  return raw;
}

// Two predictions of one vehicle are one instance; another vehicle's is another.
TEST(RawType, PredictionsOfOneVehicleAreOneInstance) {
  RawType raw("rover::msg::Prediction", true);
  msg::Prediction a;
  a.vehicle_id("rover1");
  a.seq(1);
  msg::Prediction b = a;
  b.seq(2);
  b.warning("rear pod meets a 0.40 m riser in 1.2 s: climb margin 1.30");
  msg::Prediction c = a;
  c.vehicle_id("rover2");
  RawSample ra = Serialized(a), rb = Serialized(b), rc = Serialized(c);
  eprosima::fastrtps::rtps::InstanceHandle_t ha, hb, hc;
  ASSERT_TRUE(raw.getKey(&ra, &ha, false));
  ASSERT_TRUE(raw.getKey(&rb, &hb, false));
  ASSERT_TRUE(raw.getKey(&rc, &hc, false));
  EXPECT_EQ(ha, hb);
  EXPECT_NE(ha, hc);
}

}  // namespace
}  // namespace rover::dds
