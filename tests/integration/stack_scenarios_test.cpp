// The whole stack as it is deployed: rover-vehicle, rover-operator and
// rover-bridge as separate processes on a private DDS domain.
//  1. The demo: the operator drives the step-climb mission over the step course
//     while the bridge records; the rover climbs the step, the recording holds the
//     expected topics and counts, snapshots exist.
//  2./3. The operator killed (SIGKILL) or frozen (SIGSTOP) mid-drive: the vehicle
//     stops within cmd_timeout + 2 periods; it moves again only on fresh enabled
//     commands (a restarted operator, or the resumed one).
#include <signal.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>

#include "rover/mcap/reader.hpp"
#include "run_score.hpp"
#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class StackScenario : public StackTest {
 protected:
  std::unique_ptr<Process> Operator(const std::string& mission, const std::string& tag) {
    return Process::Start({ROVER_OPERATOR_BIN, "--domain", D(), "--mission", mission, "--output-dir",
                           (out_ / ("snapshots-" + tag)).string(), "--snapshot-period", "1",
                           "--wait-for-vehicle", "20"});
  }
  std::string WriteMission(const std::string& name, const std::string& text) {
    const auto path = out_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
};

int CountPngs(const fs::path& dir) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".png") continue;
    std::ifstream in(e.path(), std::ios::binary);
    char sig[8] = {};
    in.read(sig, 8);
    if (std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8)) ++n;
  }
  return n;
}

TEST_F(StackScenario, DemoClimbsTheStepWhileTheBridgeRecords) {
  const std::string recording = (out_ / "demo.mcap").string();
  auto bridge = Process::Start({ROVER_BRIDGE_BIN, "record", "--domain", D(), "-o", recording});
  // The model runs on the simulator's configuration (--estimator truth) so that this
  // end-to-end check is deterministic: the vehicle's own estimate (what scripts/demo.sh
  // runs) climbs live too (scripts/demo-climbs.sh counts it, docs/BENCHMARKS.md
  // "Estimator closed loop"), but that closed loop depends on DDS timing and is chaotic,
  // so it is asserted seeded, without DDS, in
  // vehicle/estimator/test/estimator_closed_loop_test.cpp.
  auto vehicle = Process::Start(Vehicle({"--course", "step40", "--estimator", "truth"}));
  ASSERT_TRUE(bridge && vehicle);
  ASSERT_TRUE(WaitUntil([&] { return monitor_->Count() > 0; }, 20s)) << vehicle->LogTail();
  msg::VehicleState start;
  ASSERT_TRUE(monitor_->HasLatest(&start));
  auto op = Operator(std::string(ROVER_SOURCE_DIR) + "/missions/step_climb.mission", "demo");
  const auto code = op->Wait(60s);
  ASSERT_TRUE(code.has_value()) << op->LogTail();
  EXPECT_EQ(*code, 0) << op->LogTail();
  EXPECT_TRUE(WaitAtRest(*monitor_, 10s)) << vehicle->LogTail();
  msg::VehicleState end;
  ASSERT_TRUE(monitor_->HasLatest(&end));
  // The vehicle's own pose (its odometry) went forward.
  EXPECT_GT(end.position_w_m().x() - start.position_w_m().x(), 2.5) << vehicle->LogTail();
  EXPECT_GT(CountPngs(out_ / "snapshots-demo"), 5);

  // Stop the recorder cleanly, then read the file back.
  bridge->Signal(SIGINT);
  ASSERT_EQ(bridge->Wait(20s).value_or(-1), 0) << bridge->LogTail();
  // The step (0.40 m, at course x = 2.5 m) is behind all three pods and O is 0.40 m
  // higher: the rover climbed it, as the recorded truth says.
  const RunScore score = ScoreRecording(recording);
  EXPECT_GT(score.travelled_m(), 2.5) << score.Describe();
  EXPECT_NEAR(score.true_displacement_m[2], 0.40, 0.05) << score.Describe();
  rover::mcap::Reader reader;
  ASSERT_TRUE(reader.Open(recording).ok()) << bridge->LogTail();
  std::map<std::string, uint64_t> counts;
  for (const auto& [id, channel] : reader.channels()) {
    const auto it = reader.statistics().channel_message_counts.find(id);
    counts[channel.topic] = it == reader.statistics().channel_message_counts.end() ? 0 : it->second;
  }
  // ~15 s of mission plus start-up: state at 50 Hz, commands at 50 Hz, diagnostics at 1 Hz.
  EXPECT_GT(counts["rt/rover/state"], 50u * 12u);
  EXPECT_GT(counts["rt/rover/cmd"], 50u * 12u);
  EXPECT_EQ(counts["rt/rover/description"], 1u);
  EXPECT_GE(counts["rt/rover/diagnostics"], 10u);
  for (const auto& [id, schema] : reader.schemas()) EXPECT_EQ(schema.encoding, "omgidl") << schema.name;

  // An independent reader (Foxglove's MCAP and OMG IDL packages, on Node) decodes the
  // recorded VehicleState; its values equal what the vehicle published to us.
  ROVER_REQUIRE_NODE_READERS();
  nlohmann::json json;
  const CommandResult read = RunNodeReader("read_mcap.mjs", recording, "--last 200", &json);
  ASSERT_EQ(read.exit_code, 0) << read.output.substr(0, 2000);
  ASSERT_FALSE(json.is_discarded()) << read.output.substr(0, 2000);
  EXPECT_TRUE(json["summaryMatches"].get<bool>());
  const auto& topic = json["topics"]["rt/rover/state"];
  EXPECT_EQ(topic["schemaName"].get<std::string>(), "rover::msg::VehicleState");
  const int compared = ForEachRecordedState(topic["lastMessages"], *monitor_, ExpectSameStateFields);
  EXPECT_GT(compared, 150) << "too few recorded states matched what the vehicle published";

  // The margin prediction (docs/ASSIST.md) is recorded like any topic and decodes with
  // Foxglove's readers: every sample, at the vehicle's 5 Hz, valid once the rover drives;
  // the vehicle announced the step to the rear pod once, in its log.
  const auto& prediction = json["topics"]["rt/rover/prediction"];
  EXPECT_EQ(prediction["schemaName"].get<std::string>(), "rover::msg::Prediction");
  EXPECT_EQ(prediction["decoded"].get<uint64_t>(), counts["rt/rover/prediction"]);
  const auto& last = prediction["lastMessages"];
  ASSERT_GT(last.size(), 50u);
  const double span_s = (std::stod(last.back()["logTime"].get<std::string>()) -
                         std::stod(last.front()["logTime"].get<std::string>())) *
                        1e-9;
  EXPECT_GE(static_cast<double>(last.size() - 1) / span_s, 4.9);
  EXPECT_TRUE(last.back()["message"]["valid"].get<bool>());
  EXPECT_EQ(last.back()["message"]["samples"].size(), 31u);
  const std::string log = ReadFile(vehicle->log_path());
  EXPECT_NE(log.find("rear pod meets a "), std::string::npos) << vehicle->LogTail();
}

TEST_F(StackScenario, VehicleRestartedTheOperatorShowsLinkLossAndRecovery) {
  auto vehicle = Process::Start(Vehicle({"--course", "flat"}));
  const auto mission = WriteMission("long.mission", "0.5 hold\n60 vx=0.3\n");
  auto op = Operator(mission, "restart");
  ASSERT_TRUE(WaitDriving(*monitor_, 30s)) << vehicle->LogTail() << op->LogTail();
  auto op_log = [&] { return ReadFile(op->log_path()); };
  vehicle->Signal(SIGKILL);
  vehicle->Wait(5s);
  EXPECT_TRUE(WaitUntil([&] { return op_log().find("link to rover1 lost") != std::string::npos; }, 5s))
      << op->LogTail();
  auto restarted = Process::Start(Vehicle({"--course", "flat"}));
  EXPECT_TRUE(WaitUntil([&] { return op_log().find("link to rover1 restored") != std::string::npos; }, 20s))
      << op->LogTail() << restarted->LogTail();
  // The new vehicle process obeys the running operator's fresh enabled commands.
  EXPECT_TRUE(WaitDriving(*monitor_, 20s)) << restarted->LogTail();
}

TEST_F(StackScenario, OperatorKilledMidDriveStopsTheVehicleAndOnlyAFreshOperatorRestartsIt) {
  auto vehicle = Process::Start(Vehicle({"--course", "flat"}));
  const auto mission = WriteMission("long.mission", "0.5 hold\n60 vx=0.3\n");
  auto op = Operator(mission, "killed");
  ASSERT_TRUE(WaitDriving(*monitor_, 30s)) << vehicle->LogTail() << op->LogTail();
  const std::size_t before = monitor_->Count();
  op->Signal(SIGKILL);
  ExpectWatchdogStopInTime(*monitor_, before, "operator SIGKILL");
  // A second of states with nobody commanding: every one at zero.
  const std::size_t stopped = monitor_->Count();
  ASSERT_TRUE(WaitForStates(*monitor_, stopped + static_cast<std::size_t>(kStateRateHz), 10s));
  ExpectWheelsZeroSince(*monitor_, stopped, "moved with no operator");
  auto again = Operator(mission, "restarted");
  EXPECT_TRUE(WaitDriving(*monitor_, 30s)) << vehicle->LogTail() << again->LogTail();
}

TEST_F(StackScenario, OperatorFrozenMidDriveStopsTheVehicleAndResumesOnFreshCommands) {
  auto vehicle = Process::Start(Vehicle({"--course", "flat"}));
  const auto mission = WriteMission("long.mission", "0.5 hold\n60 vx=0.3\n");
  auto op = Operator(mission, "frozen");
  ASSERT_TRUE(WaitDriving(*monitor_, 30s)) << vehicle->LogTail() << op->LogTail();
  const std::size_t before = monitor_->Count();
  op->Signal(SIGSTOP);
  ExpectWatchdogStopInTime(*monitor_, before, "operator SIGSTOP");
  // Frozen for a second of states, all at zero, then resumed.
  const std::size_t stopped = monitor_->Count();
  ASSERT_TRUE(WaitForStates(*monitor_, stopped + static_cast<std::size_t>(kStateRateHz), 10s));
  ExpectWheelsZeroSince(*monitor_, stopped, "moved while the operator was frozen");
  op->Signal(SIGCONT);
  EXPECT_TRUE(WaitDriving(*monitor_, 10s)) << vehicle->LogTail() << op->LogTail();
}

}  // namespace
}  // namespace rover::testing
