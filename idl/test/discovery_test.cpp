// Which discovery servers a process uses: ROS 2's ROS_DISCOVERY_SERVER semantics (a
// position is a server id, empty entries skip one), the flag over the variable, and
// every malformed entry refused with a message naming it.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "rover/dds/discovery.hpp"

namespace rover::dds {
namespace {

EnvLookup FakeEnv(const std::map<std::string, std::string>& vars) {
  return [vars](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

TEST(DiscoveryServers, PositionIsTheIdAndEmptyEntriesSkipOne) {
  const auto servers = ParseDiscoveryServers("10.0.0.1:11811;;10.0.0.3;127.0.0.1:14520", ';', "test");
  ASSERT_TRUE(servers.ok()) << servers.status().message();
  ASSERT_EQ(servers->size(), 3u);
  EXPECT_EQ((*servers)[0], (DiscoveryServer{0, "10.0.0.1", 11811}));
  EXPECT_EQ((*servers)[1], (DiscoveryServer{2, "10.0.0.3", kDefaultDiscoveryServerPort}));
  EXPECT_EQ((*servers)[2], (DiscoveryServer{3, "127.0.0.1", 14520}));
  EXPECT_EQ((*servers)[1].ToString(), "10.0.0.3:11811 (id 2)");
  const auto second_only = ParseDiscoveryServers(";10.0.0.2", ';', "test");
  ASSERT_TRUE(second_only.ok());
  ASSERT_EQ(second_only->size(), 1u);
  EXPECT_EQ(second_only->front().id, 1);
}

TEST(DiscoveryServers, EmptyListsAreSimpleDiscoveryAndAnyIsThisHost) {
  for (const char* text : {"", ";", ";;;"}) {
    const auto servers = ParseDiscoveryServers(text, ';', "test");
    ASSERT_TRUE(servers.ok()) << text;
    EXPECT_TRUE(servers->empty()) << text;
  }
  const auto any = ParseDiscoveryServers("0.0.0.0:12000", ';', "test");
  ASSERT_TRUE(any.ok());
  EXPECT_EQ(any->front().address, "127.0.0.1");
  EXPECT_TRUE(AllOnLoopback(*any));
  EXPECT_FALSE(AllOnLoopback({{0, "127.0.0.1", 1}, {1, "10.0.0.1", 1}}));
}

TEST(DiscoveryServers, MalformedEntriesNameThemselvesAndTheSource) {
  for (const char* text : {"server.local:11811", "10.0.0.1:0", "10.0.0.1:65536", "10.0.0.1:", "10.0.0.1:80x",
                           "[::1]:11811", "10.0.0:11811", "10.0.0.1:11811:1"}) {
    const auto servers = ParseDiscoveryServers(std::string("10.0.0.9,") + text, ',', "--discovery-server");
    ASSERT_FALSE(servers.ok()) << text;
    EXPECT_EQ(servers.status().code(), StatusCode::kInvalidArgument);
    const std::string& message = servers.status().message();
    EXPECT_NE(message.find("--discovery-server"), std::string::npos) << message;
    EXPECT_NE(message.find(std::string("'") + text + "'"), std::string::npos) << message;
  }
  std::string many;
  for (int i = 0; i <= kMaxDiscoveryServers; ++i) many += ";";
  many += "10.0.0.1";
  EXPECT_FALSE(ParseDiscoveryServers(many, ';', "test").ok());
}

TEST(DiscoveryServers, FastDdsPrefixCarriesTheIdInTheThirdOctet) {
  EXPECT_EQ(DiscoveryServerGuidPrefix(0), "44.53.00.5f.45.50.52.4f.53.49.4d.41");
  EXPECT_EQ(DiscoveryServerGuidPrefix(1), "44.53.01.5f.45.50.52.4f.53.49.4d.41");
  EXPECT_EQ(DiscoveryServerGuidPrefix(255), "44.53.ff.5f.45.50.52.4f.53.49.4d.41");
}

TEST(DiscoveryServers, FlagWinsOverTheEnvironmentVariable) {
  const EnvLookup env = FakeEnv({{"ROS_DISCOVERY_SERVER", "10.0.0.5:11811;10.0.0.6:11811"}});
  const auto from_env = ResolveDiscoveryServers({}, env);
  ASSERT_TRUE(from_env.ok());
  EXPECT_EQ(from_env->source, "ROS_DISCOVERY_SERVER");
  ASSERT_EQ(from_env->servers.size(), 2u);
  EXPECT_EQ(from_env->servers[1], (DiscoveryServer{1, "10.0.0.6", 11811}));
  EXPECT_TRUE(from_env->note.empty());

  // A repeated flag is one list: the second flag's entry is server 1.
  const auto from_flag = ResolveDiscoveryServers({"127.0.0.1:12000", "127.0.0.1:12001"}, env);
  ASSERT_TRUE(from_flag.ok());
  EXPECT_EQ(from_flag->source, "--discovery-server");
  ASSERT_EQ(from_flag->servers.size(), 2u);
  EXPECT_EQ(from_flag->servers[1], (DiscoveryServer{1, "127.0.0.1", 12001}));
  EXPECT_NE(from_flag->note.find("ROS_DISCOVERY_SERVER ignored"), std::string::npos);

  // An empty flag is simple discovery, whatever the environment says.
  const auto empty_flag = ResolveDiscoveryServers({""}, env);
  ASSERT_TRUE(empty_flag.ok());
  EXPECT_TRUE(empty_flag->servers.empty());

  const auto nothing = ResolveDiscoveryServers({}, FakeEnv({}));
  ASSERT_TRUE(nothing.ok());
  EXPECT_TRUE(nothing->servers.empty());
  EXPECT_TRUE(nothing->source.empty());
}

TEST(DiscoveryServers, AMalformedEnvironmentVariableIsNamed) {
  const auto bad =
      ResolveDiscoveryServers({}, FakeEnv({{"ROS_DISCOVERY_SERVER", "10.0.0.1:11811;rover-ds"}}));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("ROS_DISCOVERY_SERVER: 'rover-ds'"), std::string::npos)
      << bad.status().message();
}

}  // namespace
}  // namespace rover::dds
