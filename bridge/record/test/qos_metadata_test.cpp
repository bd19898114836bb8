#include "rover/record/qos_metadata.hpp"

#include <gtest/gtest.h>

namespace rover::record {
namespace {
using topics::Durability;
using topics::Reliability;

TEST(QosMetadata, RoundTripsEveryField) {
  TopicDescription d;
  d.topic = "rt/rover/estop";
  d.type_name = "rover::msg::EmergencyStop";
  d.keyed = true;
  d.qos = {Reliability::kReliable, Durability::kTransientLocal};
  const auto metadata = ToMetadata(d);
  EXPECT_EQ(metadata.at("reliability"), "reliable");
  EXPECT_EQ(metadata.at("durability"), "transient_local");
  EXPECT_EQ(metadata.at("type_name"), "rover::msg::EmergencyStop");
  EXPECT_EQ(metadata.at("topic_kind"), "keyed");
  const auto back = FromMetadata(d.topic, metadata);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->type_name, d.type_name);
  EXPECT_TRUE(back->keyed);
  EXPECT_EQ(back->qos.reliability, Reliability::kReliable);
  EXPECT_EQ(back->qos.durability, Durability::kTransientLocal);
}

TEST(QosMetadata, MissingKeysTakeDefaults) {
  const auto defaults = FromMetadata("t", {});
  ASSERT_TRUE(defaults.ok()) << defaults.status().ToString();
  EXPECT_EQ(defaults->qos.reliability, Reliability::kReliable);
  EXPECT_EQ(defaults->qos.durability, Durability::kVolatile);
  EXPECT_FALSE(defaults->keyed);
}

TEST(QosMetadata, UnknownValuesAreParseErrorsNamingTopicKeyAndValue) {
  const auto reliability = FromMetadata("rt/a", {{"reliability", "sometimes"}});
  ASSERT_FALSE(reliability.ok());
  EXPECT_EQ(reliability.status().code(), rover::StatusCode::kParseError);
  EXPECT_EQ(reliability.status().message(), "rt/a: unknown reliability 'sometimes' in channel metadata");
  const auto durability = FromMetadata("rt/b", {{"durability", "eternal"}});
  ASSERT_FALSE(durability.ok());
  EXPECT_EQ(durability.status().message(), "rt/b: unknown durability 'eternal' in channel metadata");
  const auto kind = FromMetadata("rt/c", {{"topic_kind", "maybe"}});
  ASSERT_FALSE(kind.ok());
  EXPECT_EQ(kind.status().message(), "rt/c: unknown topic_kind 'maybe' in channel metadata");
}

TEST(QosMetadata, SchemaNameDropsLeadingScope) {
  EXPECT_EQ(SchemaNameOf("::rover::msg::VehicleState"), "rover::msg::VehicleState");
  EXPECT_EQ(SchemaNameOf("rover::msg::VehicleState"), "rover::msg::VehicleState");
}

}  // namespace
}  // namespace rover::record
