#include "rover/idl/schemas.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "rover/idl/topics.hpp"

namespace rover::idl {
namespace {

TEST(Schemas, EveryTopicTypeHasASelfContainedSchema) {
  for (const auto& topic : topics::kTopics) {
    const auto schema = SchemaForType(topic.type_name);
    ASSERT_TRUE(schema.has_value()) << topic.type_name;
    EXPECT_EQ(schema->name, topic.type_name);
    EXPECT_EQ(schema->encoding, "omgidl");
    // Foxglove's omgidl parser takes no preprocessor directives.
    EXPECT_EQ(schema->text.find("#include"), std::string::npos) << schema->file_name;
    EXPECT_EQ(schema->text.find("#pragma"), std::string::npos) << schema->file_name;
  }
}

TEST(Schemas, LeadingScopeIsDroppedAndUnknownTypesAreAbsent) {
  const auto schema = SchemaForType("::rover::msg::VehicleState");
  ASSERT_TRUE(schema.has_value());
  EXPECT_EQ(schema->name, "rover::msg::VehicleState");
  EXPECT_FALSE(SchemaForType("rover::msg::NoSuchType").has_value());
  EXPECT_FALSE(SchemaForType("VehicleState").has_value());  // not fully scoped
  EXPECT_FALSE(SchemaForType("").has_value());
}

TEST(Schemas, StructNamesFollowModulesAndIgnoreComments) {
  const auto names = StructNamesInIdl(R"(
    // struct Fake { long x; };
    module a { /* struct Hidden {}; */ module b {
      struct Inner { long x; };
    }; struct Outer { a::b::Inner i; }; };
    struct Top { long y; };)");
  EXPECT_EQ(names, (std::vector<std::string>{"a::b::Inner", "a::Outer", "Top"}));
  const auto all = KnownTypeNames();
  EXPECT_NE(std::find(all.begin(), all.end(), "geometry_msgs::msg::dds_::Twist_"), all.end());
  EXPECT_NE(std::find(all.begin(), all.end(), "foxglove::Time"), all.end());
}

}  // namespace
}  // namespace rover::idl

namespace rover::idl {
namespace {

TEST(Schemas, Ros2StandardTopicsHaveSelfContainedSchemas) {
  for (const auto& topic : topics::kTopics) {
    if (topic.group != topics::TopicGroup::kRos2) continue;
    const auto schema = SchemaForType(topic.type_name);
    ASSERT_TRUE(schema.has_value()) << topic.type_name;
    EXPECT_EQ(schema->name, topic.type_name);
    EXPECT_EQ(schema->text.find("#include"), std::string::npos) << schema->file_name;
    // The inlined include brings the types the file refers to.
    EXPECT_NE(schema->text.find("struct Vector3_"), std::string::npos) << schema->file_name;
  }
}

}  // namespace
}  // namespace rover::idl
