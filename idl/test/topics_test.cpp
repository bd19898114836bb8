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

// The rules every row of the table follows, whatever its values: a violation is a QoS
// combination that DDS accepts but that does not do what the row's comment promises.
TEST(Topics, EveryRowFollowsTheQosRules) {
  for (const auto& t : topics::kTopics) {
    // A late joiner gets the latched sample only by repair, which needs reliability.
    if (t.qos.durability != topics::Durability::kVolatile) {
      EXPECT_EQ(t.qos.reliability, topics::Reliability::kReliable) << t.name;
    }
    // Heartbeats exist only on reliable writers.
    if (t.qos.heartbeat_period_s > 0.0) {
      EXPECT_EQ(t.qos.reliability, topics::Reliability::kReliable) << t.name;
    }
    EXPECT_GE(t.qos.deadline_s, 0.0) << t.name;
    // Rows that share a topic name (one name, two ROS 2 types) must match the same
    // readers, so their QoS is the same.
    for (const auto& other : topics::kTopics) {
      if (&other == &t || other.name != t.name) continue;
      EXPECT_EQ(other.qos.reliability, t.qos.reliability) << t.name;
      EXPECT_EQ(other.qos.durability, t.qos.durability) << t.name;
      EXPECT_EQ(other.qos.history_depth, t.qos.history_depth) << t.name;
      EXPECT_EQ(other.qos.deadline_s, t.qos.deadline_s) << t.name;
    }
  }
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
