// Discovery through a Fast DDS Discovery Server (`fastdds discovery`) with the real
// executables: a server on loopback (the variable and the flag), a redundant pair with
// one server down, usage errors for malformed lists, and on separate hosts (network namespaces,
// support/netns.hpp) a server host, two vehicle hosts and a recorder host; a wrong server address named
// within the timeout; the server killed and restarted under a driving vehicle.
#include <signal.h>

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "discovery_server.hpp"
#include "netns.hpp"
#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

constexpr int kServerPort = 11811;

int CountOf(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

class DiscoveryServer : public StackTest {
 protected:
  void SetUp() override {
    StackTest::SetUp();
    tool_ = FastddsTool();
    if (tool_.empty()) {
      if (std::getenv("CI") != nullptr) FAIL() << "fastdds missing: scripts/setup.sh installs fastdds-tools";
      GTEST_SKIP() << "fastdds missing (fastdds-tools; scripts/setup.sh)";
    }
  }
  // rover-bridge record for `seconds` into `file` (in out_), then `extra`.
  std::vector<std::string> Recorder(const std::string& file, double seconds,
                                    const std::vector<std::string>& extra) const {
    std::vector<std::string> argv{ROVER_BRIDGE_BIN,
                                  "record",
                                  "--domain",
                                  D(),
                                  "-o",
                                  (out_ / file).string(),
                                  "--duration",
                                  std::to_string(seconds),
                                  "--progress-interval",
                                  "0"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  }
  std::string tool_;
};

TEST_F(DiscoveryServer, MalformedServersAreUsageErrorsNamingTheEntry) {
  // Fast DDS 2.9 has no secure discovery server: with security it is refused, too.
  const std::string keystore = (out_ / "keystore").string();
  ASSERT_EQ(RunCommand(std::string(ROVER_KEYSTORE_BIN) + " init " + keystore + " >/dev/null && " +
                       ROVER_KEYSTORE_BIN + " create-enclave " + keystore + " vehicle >/dev/null")
                .exit_code,
            0);
  struct Case {
    std::vector<std::string> args;
    std::string env;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--discovery-server", "10.0.0.1:99999"}, "", "'10.0.0.1:99999'"},
      {{"--discovery-server", "rover-ds:11811"}, "", "host names and IPv6 are not taken"},
      {{}, "ROS_DISCOVERY_SERVER=127.0.0.1:11811;ds.local", "ROS_DISCOVERY_SERVER: 'ds.local'"},
      {{"--network", "localhost", "--discovery-server", "10.0.0.1"}, "", "cannot reach discovery server"},
      {{"--discovery-server", "127.0.0.1:12000", "--network", "udp", "--peer", "10.0.0.2"},
       "",
       "the servers are the only peers"},
      {{"--security-keystore", keystore, "--security-enclave", "vehicle"},
       "ROS_DISCOVERY_SERVER=127.0.0.1:12000",
       "cannot secure a discovery server"},
  };
  for (const Case& c : cases) {
    ProcessOptions options;
    if (!c.env.empty()) options.extra_env = {c.env};
    auto vehicle = Process::Start(Vehicle(c.args), options);
    ASSERT_TRUE(vehicle);
    ExpectExit(*vehicle, 2, 10s, "rover-vehicle with a bad discovery server");
    EXPECT_NE(ReadFile(vehicle->log_path()).find(c.expected), std::string::npos) << vehicle->LogTail();
  }
}

// A client profile with its own server list (docs/DEPLOYMENT.md "With a DDS profile").
constexpr const char* kClientProfile = R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name="roverlink"><rtps><builtin><discovery_config>
    <discoveryProtocol>CLIENT</discoveryProtocol>
    <discoveryServersList>
      <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41"><metatrafficUnicastLocatorList>
        <locator><udpv4><address>127.0.0.1</address><port>1</port></udpv4></locator>
      </metatrafficUnicastLocatorList></RemoteServer>
    </discoveryServersList>
  </discovery_config></builtin></rtps></participant>
</profiles></dds>
)";

TEST_F(DiscoveryServer, AProfileWithItsOwnDiscoveryIsTheOnePlaceForIt) {
  const std::string profile = (out_ / "client.xml").string();
  ASSERT_EQ(RunCommand("cat > '" + profile + "' <<'EOF'\n" + kClientProfile + "EOF\n").exit_code, 0);
  auto refused = Process::Start(Vehicle({"--dds-profile", profile, "--discovery-server", "127.0.0.1:12000"}));
  ASSERT_TRUE(refused);
  ExpectExit(*refused, 2, 10s, "--discovery-server beside a client profile");
  EXPECT_NE(ReadFile(refused->log_path()).find("sets its own discovery"), std::string::npos)
      << refused->LogTail();
  // The variable is ignored there, saying so; the profile's server is watched like any.
  ProcessOptions env;
  env.extra_env = {"ROS_DISCOVERY_SERVER=127.0.0.1:12000"};
  auto vehicle =
      Process::Start(Vehicle({"--dds-profile", profile, "--discovery-timeout", "1", "--duration", "3"}), env);
  ASSERT_TRUE(vehicle);
  ExpectExit(*vehicle, 0, 20s, "rover-vehicle on a client profile");
  const std::string log = ReadFile(vehicle->log_path());
  EXPECT_NE(log.find("ROS_DISCOVERY_SERVER ignored: profile 'roverlink' sets its own discovery"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("no discovery server answered yet (1 s): 127.0.0.1:1 (id 0)"), std::string::npos) << log;
}

TEST_F(DiscoveryServer, OnLoopbackTheVehicleAndTheRecorderMeetThroughIt) {
  // Below every DDS port (7400 + 250 * domain ...), one per test domain.
  const std::string port = std::to_string(6000 + domain_);
  const std::string server = "127.0.0.1:" + port;
  auto ds = Process::Start(DiscoveryServerArgv(tool_, "127.0.0.1", 6000 + domain_));
  // The flag beats the variable, whose server does not exist.
  ProcessOptions wrong_env;
  wrong_env.extra_env = {"ROS_DISCOVERY_SERVER=127.0.0.1:1"};
  auto vehicle = Process::Start(
      Vehicle({"--vehicle-id", "rover1", "--course", "flat", "--discovery-server", server}), wrong_env);
  // The recorder takes its server from the variable (ROS 2 semantics).
  ProcessOptions env;
  env.extra_env = {"ROS_DISCOVERY_SERVER=" + server};
  auto recorder = Process::Start(Recorder("loopback.mcap", 5.0, {}), env);
  ASSERT_TRUE(ds && vehicle && recorder);
  ExpectExit(*recorder, 0, 30s, "rover-bridge record");
  const auto states = RecordedStates((out_ / "loopback.mcap").string());
  ASSERT_TRUE(states.count("rover1")) << recorder->LogTail() << vehicle->LogTail() << ds->LogTail();
  EXPECT_GT(states.at("rover1").size(), 50u) << "5 s of a 50 Hz state, less the start";
  const std::string vlog = ReadFile(vehicle->log_path());
  EXPECT_NE(vlog.find("ROS_DISCOVERY_SERVER ignored: --discovery-server is given"), std::string::npos)
      << vlog;
  EXPECT_NE(vlog.find("discovery server " + server + " (id 0) answered"), std::string::npos) << vlog;
  EXPECT_NE(ReadFile(recorder->log_path()).find("as a super client"), std::string::npos)
      << recorder->LogTail();
}

TEST_F(DiscoveryServer, OfTwoRedundantServersOneIsEnoughAndTheSilentOneIsNamed) {
  // Server 0 is down, server 1 up: every client lists both, as a redundant pair.
  const std::string down = "127.0.0.1:" + std::to_string(6000 + domain_);
  const std::string up = "127.0.0.1:" + std::to_string(6500 + domain_);
  auto ds = Process::Start(DiscoveryServerArgv(tool_, "127.0.0.1", 6500 + domain_, 1));
  const std::vector<std::string> both{"--discovery-server", down + "," + up, "--discovery-timeout", "2"};
  std::vector<std::string> vargv{"--vehicle-id", "rover1", "--course", "flat"};
  vargv.insert(vargv.end(), both.begin(), both.end());
  auto vehicle = Process::Start(Vehicle(vargv));
  auto recorder = Process::Start(Recorder("redundant.mcap", 5.0, both));
  ASSERT_TRUE(ds && vehicle && recorder);
  ExpectExit(*recorder, 0, 30s, "rover-bridge record");
  const auto states = RecordedStates((out_ / "redundant.mcap").string());
  ASSERT_TRUE(states.count("rover1")) << recorder->LogTail() << vehicle->LogTail();
  EXPECT_GT(states.at("rover1").size(), 40u);
  const std::string vlog = ReadFile(vehicle->log_path());
  EXPECT_NE(vlog.find("discovery server " + up + " (id 1) answered"), std::string::npos) << vlog;
  EXPECT_NE(vlog.find("discovery server " + down + " (id 0) has not answered within 2 s (another one did)"),
            std::string::npos)
      << vlog;
}

class DiscoveryServerHosts : public DiscoveryServer {
 protected:
  void SetUp() override {
    DiscoveryServer::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    if (const std::string why = NetnsHosts::Unavailable(); !why.empty()) GTEST_SKIP() << why;
  }
  // A process on host k.
  static std::unique_ptr<Process> On(const NetnsHosts& hosts, int k, const std::vector<std::string>& argv) {
    return Process::Start(argv, ProcessOptions{"", {}, hosts.ExecIn(k)});
  }
  std::vector<std::string> HostVehicle(const std::string& id, const std::string& server) const {
    return Vehicle({"--vehicle-id", id, "--course", "flat", "--discovery-server", server});
  }
};

TEST_F(DiscoveryServerHosts, TwoVehicleHostsAndARecorderHostMeetThroughAServerHost) {
  NetnsHosts hosts(4);  // 0: the server, 1 and 2: a vehicle each, 3: the recorder
  ASSERT_TRUE(hosts.ok()) << hosts.error();
  const std::string server = hosts.Address(0) + ":" + std::to_string(kServerPort);
  auto ds = On(hosts, 0, DiscoveryServerArgv(tool_, hosts.Address(0), kServerPort));
  // The default transports (shared memory + UDP): the server is off loopback, so UDP
  // leaves 127.0.0.1 by itself.
  auto v1 = On(hosts, 1, HostVehicle("rover1", server));
  auto v2 = On(hosts, 2, HostVehicle("rover2", server));
  auto recorder = On(hosts, 3, Recorder("hosts.mcap", 6.0, {"--discovery-server", server}));
  ASSERT_TRUE(ds && v1 && v2 && recorder);
  ExpectExit(*recorder, 0, 30s, "rover-bridge record");
  const auto states = RecordedStates((out_ / "hosts.mcap").string());
  for (const char* id : {"rover1", "rover2"}) {
    ASSERT_TRUE(states.count(id)) << id << " never recorded\n"
                                  << recorder->LogTail() << v1->LogTail() << v2->LogTail() << ds->LogTail();
    // 6 s of a 50 Hz state, less discovery and the vehicle's start.
    EXPECT_GT(states.at(id).size(), 75u) << id;
    EXPECT_LT(LongestGapS(states.at(id)), 1.0) << id;
  }
}

TEST_F(DiscoveryServerHosts, AWrongServerAddressIsNamedWithinTheTimeout) {
  NetnsHosts hosts(2);
  ASSERT_TRUE(hosts.ok()) << hosts.error();
  const std::string wrong = hosts.UnusedAddress() + ":" + std::to_string(kServerPort);
  auto vehicle = On(
      hosts, 0, Vehicle({"--vehicle-id", "rover1", "--discovery-server", wrong, "--discovery-timeout", "2"}));
  auto recorder =
      On(hosts, 1, Recorder("wrong.mcap", 4.0, {"--discovery-server", wrong, "--discovery-timeout", "2"}));
  ASSERT_TRUE(vehicle && recorder);
  // The vehicle keeps running (stopped, it harms nobody) and says what is wrong.
  EXPECT_TRUE(
      WaitForLogMatch(*vehicle, "no discovery server answered yet \\(2 s\\): " + wrong + " \\(id 0\\)", 6s))
      << vehicle->LogTail();
  EXPECT_TRUE(vehicle->Running());
  // The recorder discovered nothing in its run: exit 1, naming the server.
  ExpectExit(*recorder, 1, 20s, "rover-bridge record with a wrong server");
  EXPECT_NE(ReadFile(recorder->log_path()).find("no discovery server answered during the run (" + wrong),
            std::string::npos)
      << recorder->LogTail();
}

TEST_F(DiscoveryServerHosts, AServerRestartKeepsTheVehicleDrivingAndTheRecorderResumes) {
  NetnsHosts hosts(3);  // 0: the server, 1: rover1 and its commander, 2: the recorder, later rover2
  ASSERT_TRUE(hosts.ok()) << hosts.error();
  const std::string server = hosts.Address(0) + ":" + std::to_string(kServerPort);
  // With a backup file (-b, in out_) the restarted server takes up where it stopped;
  // without one, the clients, which still hold the old server (its 20 s lease has not
  // run out), do not take the new one's announcements under the same GUID.
  const auto ds_argv = DiscoveryServerArgv(tool_, hosts.Address(0), kServerPort, 0, out_.string());
  auto ds = On(hosts, 0, ds_argv);
  auto vehicle = On(hosts, 1, HostVehicle("rover1", server));
  auto commander = On(hosts, 1,
                      {ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vehicle-id", "rover1", "--vx", "0.3",
                       "--discovery-server", server});
  auto recorder = On(hosts, 2, Recorder("restart.mcap", 18.0, {"--discovery-server", server}));
  ASSERT_TRUE(ds && vehicle && commander && recorder);
  ASSERT_TRUE(WaitForLogMatch(*vehicle, "-> DRIVING", 15s)) << vehicle->LogTail() << commander->LogTail();
  std::this_thread::sleep_for(1s);
  // Gone longer than the participants' 3 s lease: matched peers talk directly.
  ds->Signal(SIGKILL);
  ASSERT_TRUE(ds->Wait(5s).has_value());
  std::this_thread::sleep_for(5s);
  ds = On(hosts, 0, ds_argv);
  ASSERT_TRUE(ds);
  // A vehicle that starts after the restart is discovered through the new server.
  auto late = On(hosts, 2, HostVehicle("rover2", server));
  ASSERT_TRUE(late);
  ExpectExit(*recorder, 0, 40s, "rover-bridge record");
  const auto states = RecordedStates((out_ / "restart.mcap").string());
  ASSERT_TRUE(states.count("rover1")) << recorder->LogTail();
  // 50 periods: against a 5 s outage, the data path never paused.
  EXPECT_LT(LongestGapS(states.at("rover1")), 1.0) << "the data path paused while the server was down";
  EXPECT_EQ(CountOf(ReadFile(vehicle->log_path()), "-> STOPPED_NO_COMMAND"), 0) << vehicle->LogTail();
  ASSERT_TRUE(states.count("rover2")) << "the recorder did not resume discovery\n"
                                      << recorder->LogTail() << late->LogTail() << ds->LogTail();
  EXPECT_GT(states.at("rover2").size(), 25u);
}

}  // namespace
}  // namespace rover::testing
