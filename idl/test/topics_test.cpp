#include "rover/idl/topics.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "rover/dds/participant.hpp"

namespace rover {
namespace {

TEST(Topics, RosNamingAndUniqueNames) {
  std::set<std::string> names;
  for (const auto& t : topics::kAllTopics) {
    EXPECT_EQ(t.name.substr(0, 3), "rt/") << t.name;
    EXPECT_TRUE(names.insert(std::string(t.name)).second) << "duplicate " << t.name;
    EXPECT_GE(t.qos.history_depth, 1);
  }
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
  std::string error;
  ::setenv("ROS_DOMAIN_ID", "17", 1);
  EXPECT_EQ(dds::ResolveDomainId(-1, &error), 17);
  EXPECT_EQ(dds::ResolveDomainId(5, &error), 5);
  ::setenv("ROS_DOMAIN_ID", "seventeen", 1);
  EXPECT_EQ(dds::ResolveDomainId(-1, &error), -1);
  EXPECT_NE(error.find("ROS_DOMAIN_ID"), std::string::npos);
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(dds::ResolveDomainId(-1, &error), 0);
  EXPECT_EQ(dds::ResolveDomainId(233, &error), -1);
  EXPECT_NE(error.find("out of range"), std::string::npos);
}

}  // namespace
}  // namespace rover
