// Teleop over an emulated radio link (docs/LINKS.md, docs/DEPLOYMENT.md "Teleop over a
// radio link"): the vehicle and a recorder on one host, the operator on another, each
// host's egress through rover-link-emulator's `radio` profile (500 kbit/s, 150 ms +-
// 30 ms one way, 5 % loss). The step mission completes over it with dashboard frames
// on (capped by the operator's bulk flow controller), a command reaches the wheels
// within 1.5x the one-way delay, and the operator's one-way figure is the emulated one;
// on a cut the wheels stop within the command timeout, the operator says LINK LOST
// within a second, and after the link returns the vehicle moves only on a command
// produced after its stop. Root and NFQUEUE; skipped without.
#include <signal.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "stack_test.hpp"
#include "teleop_run.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

constexpr double kOneWayS = 0.150;  // the radio profile's delay

int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

class TeleopOverLink : public StackTest {
 protected:
  void SetUp() override {
    StackTest::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    if (const std::string why = EmulatedLink::Unavailable(); !why.empty()) GTEST_SKIP() << why;
  }
  TeleopRunOptions Run(const std::string& mission, std::vector<std::string> operator_args) const {
    TeleopRunOptions o;
    o.vehicle_bin = ROVER_VEHICLE_BIN;
    o.operator_bin = ROVER_OPERATOR_BIN;
    o.bridge_bin = ROVER_BRIDGE_BIN;
    o.domain = domain_;
    o.out_dir = out_;
    o.link = LinkOptions("radio");
    o.mission = mission;
    o.operator_args = std::move(operator_args);
    return o;
  }
  std::string WriteMission(const std::string& text) const {
    const std::string path = (out_ / "link.mission").string();
    std::ofstream(path) << text;
    return path;
  }
};

TEST_F(TeleopOverLink, TheStepMissionCompletesOverTheRadioWithFramesOn) {
  // The dashboard's frames go to the recorder across the link, under a 150 kbit/s cap.
  TeleopRunOptions o =
      Run(ROVER_SOURCE_DIR "/missions/step_climb.mission", {"--publish-frames", "2", "--bulk-limit", "150"});
  o.vehicle_args = {"--course", "step40"};
  const TeleopRunResult r = RunTeleopOverLink(o);
  ASSERT_EQ(r.error, "");
  ASSERT_EQ(r.operator_exit, 0) << r.logs;
  ASSERT_GT(r.recording.states.size(), 500u) << r.logs;
  EXPECT_GT(r.recording.states.back().x_m, 3.0) << "the rover did not make the step mission's distance";
  ASSERT_GT(r.command_to_wheel_s.size(), 300u);
  const double p50 = Percentile(r.command_to_wheel_s, 50);
  const double p99 = Percentile(r.command_to_wheel_s, 99);
  RecordProperty("command_to_wheel_p50_ms", std::to_string(p50 * 1e3));
  RecordProperty("command_to_wheel_p99_ms", std::to_string(p99 * 1e3));
  EXPECT_LE(p50, 1.5 * kOneWayS) << "p99 " << p99;
  RecordProperty("operator_one_way_ms", std::to_string(r.operator_one_way_s * 1e3));
  RecordProperty("operator_rtt_ms", std::to_string(r.operator_rtt_s * 1e3));
  EXPECT_NEAR(r.operator_one_way_s, kOneWayS, 0.2 * kOneWayS) << r.logs;
  EXPECT_NEAR(r.operator_rtt_s, 2 * kOneWayS, 0.2 * 2 * kOneWayS) << r.logs;
}

TEST_F(TeleopOverLink, ACutStopsTheWheelsAndOnlyACommandAfterTheStopDrivesAgain) {
  NetnsHosts hosts(2);
  ASSERT_TRUE(hosts.ok()) << hosts.error();
  std::string error;
  auto links = EmulateEveryHost(hosts, LinkOptions("radio", {"--loss", "0"}), &error);
  ASSERT_FALSE(links.empty()) << error;
  const TeleopRunOptions o = Run(WriteMission("1.0 hold\n40.0 vx=0.2\n"), {});
  auto vehicle = StartOnLinkHost(hosts, 0, Vehicle({"--course", "flat"}));
  auto recorder = StartOnLinkHost(hosts, 0,
                                  {ROVER_BRIDGE_BIN, "record", "--domain", D(), "-o",
                                   (out_ / "cut.mcap").string(), "--progress-interval", "0"});
  auto op =
      StartOnLinkHost(hosts, 1,
                      {ROVER_OPERATOR_BIN, "--domain", D(), "--mission", o.mission, "--output-dir",
                       (out_ / "op").string(), "--snapshot-period", "0", "--state-stream", "decimated"});
  ASSERT_TRUE(vehicle && recorder && op);
  ASSERT_TRUE(WaitForLogMatch(*op, "mode STOPPED -> DRIVING", 40s)) << op->LogTail() << vehicle->LogTail();
  std::this_thread::sleep_for(2s);

  const int64_t cut_ns = WallNowNs();
  const auto cut_mono = std::chrono::steady_clock::now();
  ASSERT_TRUE(CutAll(links, true));
  ASSERT_TRUE(WaitForLogMatch(*op, "link to rover1 lost", 5s)) << op->LogTail();
  const double lost_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - cut_mono).count();
  RecordProperty("link_lost_after_cut_ms", std::to_string(lost_after_s * 1e3));
  EXPECT_LE(lost_after_s, 1.0);
  // Shorter than the participants' 3 s lease: the peers stay matched, so the recorder
  // hears the first commands after the link returns as the vehicle does.
  std::this_thread::sleep_for(2s);
  const int64_t restore_ns = WallNowNs();
  ASSERT_TRUE(CutAll(links, false));
  ASSERT_TRUE(WaitForLogMatch(*op, "link to rover1 restored", 10s)) << op->LogTail();
  std::this_thread::sleep_for(3s);
  op->Signal(SIGTERM);
  ASSERT_TRUE(op->Wait(20s).has_value());
  recorder->Signal(SIGINT);
  ASSERT_TRUE(recorder->Wait(20s).has_value());

  const LinkRecording r = ReadLinkRecording((out_ / "cut.mcap").string());
  // The newest command the vehicle accepted before the cut, on its clock.
  int64_t accepted_ns = 0;
  for (const LinkState& s : r.states) {
    if (s.stamp_ns < cut_ns + 1'000'000'000 && s.command_age_s >= 0.0) {
      accepted_ns = std::max(accepted_ns, s.stamp_ns - static_cast<int64_t>(s.command_age_s * 1e9));
    }
  }
  ASSERT_GT(accepted_ns, cut_ns - 1'000'000'000) << "no command accepted just before the cut";
  // The first state after it with every wheel at zero, and the watchdog's stop.
  int64_t zero_ns = 0;
  int64_t stop_ns = 0;
  for (const LinkState& s : r.states) {
    if (zero_ns == 0 && s.stamp_ns > accepted_ns && s.max_wheel_command_radps == 0.0) zero_ns = s.stamp_ns;
    if (stop_ns == 0 && s.stamp_ns > accepted_ns && s.mode == msg::MODE_STOPPED_NO_COMMAND)
      stop_ns = s.stamp_ns;
  }
  ASSERT_GT(zero_ns, 0);
  ASSERT_GT(stop_ns, 0);
  RecordProperty("wheels_zero_after_last_command_ms",
                 std::to_string(static_cast<double>(zero_ns - accepted_ns) * 1e-6));
  EXPECT_LE(static_cast<double>(zero_ns - accepted_ns) * 1e-9, kCmdTimeoutS + 0.05);
  // Once stopped, the wheels turn again only on a command the operator produced after
  // the stop, and only after the link returned.
  std::map<std::uint64_t, int64_t> command_stamp;
  for (const LinkCommand& c : r.commands) command_stamp[c.seq] = c.stamp_ns;
  bool moved_again = false;
  for (const LinkState& s : r.states) {
    if (s.stamp_ns <= stop_ns || s.max_wheel_command_radps == 0.0) continue;
    ASSERT_GT(s.stamp_ns, restore_ns) << "the wheels turned while the link was cut";
    ASSERT_TRUE(command_stamp.count(s.last_command_seq)) << "driving on a command the recorder never saw";
    EXPECT_GT(command_stamp.at(s.last_command_seq), stop_ns) << "driving on a command from before the stop";
    moved_again = true;
    break;
  }
  EXPECT_TRUE(moved_again) << "the mission did not drive again after the link returned";
}

}  // namespace
}  // namespace rover::testing
