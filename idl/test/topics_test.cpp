#include "rover/idl/topics.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>

#include "rover/dds/participant.hpp"

namespace rover {
namespace {

TEST(Topics, RosNamingAndUniqueNames) {
  std::set<std::pair<std::string, topics::TopicGroup>> names;
  std::set<std::pair<std::string, std::string>> name_types;
  for (const auto& t : topics::kTopics) {
    EXPECT_EQ(t.name.substr(0, 3), "rt/") << t.name;
    EXPECT_TRUE(names.insert({std::string(t.name), t.group}).second) << "duplicate " << t.name;
    EXPECT_TRUE(name_types.insert({std::string(t.name), std::string(t.type_name)}).second) << t.name;
    EXPECT_GE(t.qos.history_depth, 1);
    EXPECT_NE(t.group, topics::TopicGroup::kOther) << t.name;
    // The named constants are the table's rows.
    EXPECT_EQ(&topics::Topic(t.id), &t) << t.name;
  }
  EXPECT_EQ(&topics::kState, &topics::kTopics[static_cast<std::size_t>(topics::TopicId::kState)]);
  EXPECT_EQ(topics::kCmdVel.group, topics::TopicGroup::kStack);
  EXPECT_EQ(topics::kSceneUpdate.group, topics::TopicGroup::kLive);
  EXPECT_EQ(topics::kCmdVelStamped.group, topics::TopicGroup::kRos2);
  EXPECT_EQ(topics::kCmdVelStamped.name, topics::kCmdVel.name);
  EXPECT_EQ(topics::RosName(topics::kState.name), "/rover/state");
  EXPECT_EQ(topics::RosName(topics::kCmdVel.name), "/cmd_vel");
}

TEST(Topics, QosMatchesTheDesign) {
  EXPECT_EQ(topics::kState.qos.reliability, topics::Reliability::kBestEffort);
  EXPECT_EQ(topics::kEstop.qos.durability, topics::Durability::kTransientLocal);
  EXPECT_EQ(topics::kDescription.qos.durability, topics::Durability::kTransientLocal);
  EXPECT_EQ(topics::kCmdVel.qos.history_depth, 10);
  EXPECT_GT(topics::kRoverCmd.qos.deadline_s, 0.0);
}

TEST(DomainId, FlagBeatsEnvironmentAndBadValuesAreErrors) {
  ::setenv("ROS_DOMAIN_ID", "17", 1);
  EXPECT_EQ(dds::ResolveDomainId(-1).value(), 17);
  EXPECT_EQ(dds::ResolveDomainId(5).value(), 5);
  ::setenv("ROS_DOMAIN_ID", "seventeen", 1);
  const auto not_a_number = dds::ResolveDomainId(-1);
  ASSERT_FALSE(not_a_number.ok());
  EXPECT_EQ(not_a_number.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(not_a_number.status().message().find("ROS_DOMAIN_ID='seventeen'"), std::string::npos);
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(dds::ResolveDomainId(-1).value(), 0);
  const auto out_of_range = dds::ResolveDomainId(233);
  ASSERT_FALSE(out_of_range.ok());
  EXPECT_EQ(out_of_range.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(out_of_range.status().message().find("233 out of range"), std::string::npos);
}

}  // namespace
}  // namespace rover
