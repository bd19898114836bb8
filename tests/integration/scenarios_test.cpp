// Whole-stack scenarios with real processes on a private DDS domain each:
// e-stop latching, two vehicles on one domain, and two "hosts" (network
// namespaces on one bridge, support/netns.hpp) with the link cut and restored.
#include <signal.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "netns.hpp"
#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

class Stack : public StackTest {
 protected:
  std::unique_ptr<Process> StartVehicle(const std::string& id) {
    return Process::Start(Vehicle({"--vehicle-id", id, "--course", "flat"}));
  }
  std::unique_ptr<Process> Commander(const std::string& id, std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{ROVER_TEST_COMMANDER_BIN, "--domain", std::to_string(domain_),
                                  "--vehicle-id", id};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return Process::Start(argv);
  }
  static bool Latest(const StateMonitor& m, msg::VehicleState* s) { return m.HasLatest(s); }
  static bool ModeIs(const StateMonitor& m, msg::VehicleMode mode) {
    msg::VehicleState s;
    return m.HasLatest(&s) && s.mode() == mode;
  }
};

TEST_F(Stack, EstopLatchesAndIsClearedOnlyExplicitly) {
  StateMonitor monitor(*participant_, "rover1");
  auto vehicle = StartVehicle("rover1");
  auto commander = Commander("rover1", {"--vx", "0.3"});
  ASSERT_TRUE(WaitUntil([&] { return ModeIs(monitor, msg::MODE_DRIVING); }, 20s)) << vehicle->LogTail();

  auto engage = Commander("rover1", {"--estop"});
  ASSERT_EQ(engage->Wait(20s).value_or(-1), 0) << engage->LogTail();
  ASSERT_TRUE(WaitUntil([&] { return ModeIs(monitor, msg::MODE_ESTOP); }, 5s)) << vehicle->LogTail();
  // Fresh enabled commands keep arriving for 2 s of states: the e-stop holds, wheels at zero.
  ASSERT_TRUE(WaitForStates(monitor, monitor.Count() + static_cast<std::size_t>(2 * kStateRateHz), 20s));
  msg::VehicleState s;
  ASSERT_TRUE(Latest(monitor, &s));
  EXPECT_EQ(s.mode(), msg::MODE_ESTOP);
  EXPECT_TRUE(s.estop_latched());
  EXPECT_EQ(MaxAbsWheelCommand(s), 0.0);
  // Every state since the engage has zero wheels.
  bool seen_estop = false;
  for (const auto& st : monitor.Snapshot()) {
    if (st.mode() == msg::MODE_ESTOP) seen_estop = true;
    if (seen_estop) {
      EXPECT_EQ(MaxAbsWheelCommand(st), 0.0) << "moved during e-stop, seq " << st.seq();
    }
  }

  auto clear = Commander("rover1", {"--clear-estop"});
  ASSERT_EQ(clear->Wait(20s).value_or(-1), 0) << clear->LogTail();
  // Cleared explicitly: the streaming commander's fresh enabled commands drive again.
  EXPECT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState st;
        return Latest(monitor, &st) && st.mode() == msg::MODE_DRIVING && MaxAbsWheelCommand(st) > 1.0;
      },
      10s))
      << vehicle->LogTail();
}

TEST_F(Stack, TwoVehiclesOnOneDomainOnlyTheCommandedOneMoves) {
  StateMonitor one(*participant_, "rover1");
  StateMonitor two(*participant_, "rover2");
  auto v1 = StartVehicle("rover1");
  auto v2 = StartVehicle("rover2");
  auto commander = Commander("rover1", {"--vx", "0.3"});
  ASSERT_TRUE(WaitUntil([&] { return ModeIs(one, msg::MODE_DRIVING); }, 20s)) << v1->LogTail();
  ASSERT_TRUE(WaitUntil([&] { return two.Count() > 50; }, 10s)) << v2->LogTail();
  // Two seconds of rover1's states driving.
  ASSERT_TRUE(WaitForStates(one, one.Count() + static_cast<std::size_t>(2 * kStateRateHz), 20s));
  msg::VehicleState s1, s2;
  ASSERT_TRUE(Latest(one, &s1));
  ASSERT_TRUE(Latest(two, &s2));
  EXPECT_GT(s1.position_w_m().x(), 0.3);
  for (const auto& st : two.Snapshot()) {
    EXPECT_EQ(MaxAbsWheelCommand(st), 0.0);
    EXPECT_EQ(st.mode(), msg::MODE_STARTING) << st.mode_detail();
  }
  EXPECT_NEAR(s2.position_w_m().x(), two.Snapshot().front().position_w_m().x(), 1e-6);
}

// state_probe's lines: "state <stamp_ns> <mode> <max|wheel cmd|> <x_m> <z_m> <seq>".
struct ProbeState {
  int mode = -1;
  double max_wheel = 0.0;
};
std::vector<ProbeState> ParseProbe(const std::string& text) {
  std::vector<ProbeState> states;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string tag;
    long long stamp = 0;
    ProbeState s;
    if (fields >> tag >> stamp >> s.mode >> s.max_wheel && tag == "state") states.push_back(s);
  }
  return states;
}

int CountLines(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) ++n;
  return n;
}

TEST_F(Stack, TwoHostsOverAVethLinkStopOnCutAndRecover) {
  if (const std::string why = NetnsHosts::Unavailable(); !why.empty()) GTEST_SKIP() << why;
  // Two hosts: each its own namespace and address; DDS uses only that link (UDP on the
  // hosts' addresses, no shared memory).
  NetnsHosts hosts(2);
  ASSERT_TRUE(hosts.ok()) << hosts.error();
  const std::string d = std::to_string(domain_);
  const std::string a = hosts.Address(0), b = hosts.Address(1);
  auto udp = [&](const std::string& self, const std::string& peer) {
    return std::vector<std::string>{"--network", "udp", "--interface", self, "--peer", peer, "--no-shm"};
  };
  std::vector<std::string> vargv = Vehicle({"--course", "flat"});
  for (auto& arg : udp(a, b)) vargv.push_back(arg);
  auto vehicle = Process::Start(vargv, ProcessOptions{"", {}, hosts.ExecIn(0)});
  std::vector<std::string> cargv{ROVER_TEST_COMMANDER_BIN, "--domain", d, "--vx", "0.3"};
  for (auto& arg : udp(b, a)) cargv.push_back(arg);
  auto commander = Process::Start(cargv, ProcessOptions{"", {}, hosts.ExecIn(1)});
  std::vector<std::string> pargv{ROVER_STATE_PROBE_BIN, "--domain", d, "--every", "5"};
  for (auto& arg : udp(b, a)) pargv.push_back(arg);
  auto probe = Process::Start(pargv, ProcessOptions{"", {}, hosts.ExecIn(1)});
  ASSERT_TRUE(vehicle && commander && probe);

  // Host B sees the vehicle's published state through the probe; while the link is cut
  // nobody outside host A can, so the watchdog's stop is read from the vehicle's log.
  auto probe_states = [&] { return ParseProbe(ReadFile(probe->log_path())); };
  const auto driving_seen = [&](std::size_t from) {
    const auto states = probe_states();
    for (std::size_t i = from; i < states.size(); ++i) {
      if (states[i].mode == msg::MODE_DRIVING && states[i].max_wheel > 1.0) return true;
    }
    return false;
  };
  ASSERT_TRUE(WaitUntil([&] { return driving_seen(0); }, 30s))
      << vehicle->LogTail() << commander->LogTail() << probe->LogTail();

  ASSERT_TRUE(hosts.LinkUp(0, false));
  auto vehicle_log = [&] { return ReadFile(vehicle->log_path()); };
  EXPECT_TRUE(WaitUntil([&] { return CountLines(vehicle_log(), "-> STOPPED_NO_COMMAND") >= 1; }, 5s))
      << vehicle->LogTail();
  const std::size_t probe_lines_at_cut = probe_states().size();
  // One second of the vehicle's own states (its log counts none): the probe gets nothing.
  std::this_thread::sleep_for(1s);
  EXPECT_LE(probe_states().size(), probe_lines_at_cut + 1) << "state still crossing a cut link?";

  ASSERT_TRUE(hosts.LinkUp(0, true));
  // Restored: state crosses again, and the commander's fresh commands drive the vehicle
  // (host B sees it stopped first, then driving).
  EXPECT_TRUE(WaitUntil([&] { return probe_states().size() > probe_lines_at_cut + 5; }, 30s))
      << probe->LogTail();
  EXPECT_TRUE(WaitUntil([&] { return driving_seen(probe_lines_at_cut); }, 30s)) << vehicle->LogTail();
}

}  // namespace
}  // namespace rover::testing
