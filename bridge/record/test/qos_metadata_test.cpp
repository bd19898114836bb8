#include "rover/record/qos_metadata.hpp"

#include <gtest/gtest.h>

namespace rover::record {
namespace {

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
  std::string error;
  const auto back = FromMetadata(d.topic, metadata, &error);
  ASSERT_TRUE(back.has_value()) << error;
  EXPECT_EQ(back->type_name, d.type_name);
  EXPECT_TRUE(back->keyed);
  EXPECT_EQ(back->qos.reliability, Reliability::kReliable);
  EXPECT_EQ(back->qos.durability, Durability::kTransientLocal);
}

TEST(QosMetadata, MissingKeysTakeDefaultsAndUnknownValuesAreErrors) {
  std::string error;
  const auto defaults = FromMetadata("t", {}, &error);
  ASSERT_TRUE(defaults.has_value());
  EXPECT_EQ(defaults->qos.reliability, Reliability::kReliable);
  EXPECT_EQ(defaults->qos.durability, Durability::kVolatile);
  EXPECT_FALSE(defaults->keyed);
  EXPECT_FALSE(FromMetadata("t", {{"reliability", "sometimes"}}, &error).has_value());
  EXPECT_NE(error.find("sometimes"), std::string::npos);
}

TEST(QosMetadata, SchemaNameDropsLeadingScope) {
  EXPECT_EQ(SchemaNameOf("::rover::msg::VehicleState"), "rover::msg::VehicleState");
  EXPECT_EQ(SchemaNameOf("rover::msg::VehicleState"), "rover::msg::VehicleState");
}

}  // namespace
}  // namespace rover::record
