// The vehicle drives the same closed loop over real drivers as over its in-process
// simulator: rover-sim as a second process behind the driver contract (DDS between the
// two, the default localhost transport), joint encoders off, from rest, scored from a
// recording (rt/rover/state joined with rt/rover/sim/truth on sensor_seq). The small case
// of the closed-loop benchmark (bench/closed_loop_dds.cpp: every course, five seeds,
// and frames with jitter and drops; docs/BENCHMARKS.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "live_run.hpp"
#include "rover_msgs.h"
#include "process.hpp"

namespace rover::testing {
namespace {

namespace fs = std::filesystem;

class ClosedLoopOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() / ("roverlink_closed_loop_dds_" + std::to_string(::getpid()));
    fs::remove_all(out_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(out_);
  }
  LiveRunResult Run(LiveRunOptions options) {
    options.domain = FreshDomainId();
    options.out_dir = out_.string();
    const LiveBinaries binaries{ROVER_VEHICLE_BIN, ROVER_SIM_APP_BIN, ROVER_BRIDGE_BIN,
                                ROVER_TEST_COMMANDER_BIN};
    LiveRunResult r = RunClosedLoop(binaries, options);
    std::printf("%s %s seed %u: %s (%.1f s driving)\n", options.plant.c_str(), options.course.c_str(),
                options.seed, r.score.Describe().c_str(), r.driving_s);
    return r;
  }
  static void ExpectComplete(const LiveRunResult& r) {
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.score.undecodable, 0u);
    EXPECT_GT(r.score.joined, 200u);
    EXPECT_TRUE(r.score.states_without_truth.empty())
        << "states without their truth: " << ::testing::PrintToString(r.score.states_without_truth)
        << "; truths " << r.score.first_truth_seq << ".." << r.score.last_truth_seq << ", last state's frame "
        << r.score.last_state_seq;
    EXPECT_EQ(r.score.nan_wheel_commands, 0u);
  }
  // estimator_replay on the run's recording: the frames the vehicle got, from where its
  // stream started, through the vehicle's own gate and estimator offline, give the run's
  // own gamma score, when the vehicle and the recorder each got every frame (both miss
  // none on loopback, but for a loaded machine).
  void ExpectTheReplayReproducesTheRun(const LiveRunResult& r) {
    const std::string out = (out_ / "replay.txt").string();
    ProcessOptions options;
    options.log_path = out;
    auto replay = Process::Start({ROVER_ESTIMATOR_REPLAY_BIN, r.recording, "--config",
                                  std::string(ROVER_SOURCE_DIR) + "/config/vehicle.toml"},
                                 options);
    ASSERT_TRUE(replay);
    const auto code = replay->Wait(std::chrono::seconds(60));
    ASSERT_TRUE(code.has_value() && *code == 0) << replay->LogTail();
    const std::string text = ReadFile(out);
    unsigned long long vehicle_missed = 0, replay_missed = 0;
    double replayed[3] = {0, 0, 0}, recorded[3] = {0, 0, 0};
    const auto gate_at = text.find("missed ");
    const auto frames_at = text.find("frames ");
    const auto gamma_at = text.find("replayed ");
    ASSERT_TRUE(gate_at != std::string::npos && frames_at != std::string::npos &&
                gamma_at != std::string::npos)
        << text;
    ASSERT_EQ(std::sscanf(text.c_str() + gate_at, "missed %llu", &vehicle_missed), 1) << text;
    ASSERT_EQ(std::sscanf(text.c_str() + frames_at, "frames %*u: accepted %*u, missed %llu", &replay_missed),
              1)
        << text;
    ASSERT_EQ(std::sscanf(text.c_str() + gamma_at,
                          "replayed %lf / %lf / %lf (max %*f / %*f / %*f), recorded %lf / %lf / %lf",
                          &replayed[0], &replayed[1], &replayed[2], &recorded[0], &recorded[1], &recorded[2]),
              6)
        << text;
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_NEAR(recorded[j], r.score.gamma.rms_deg[j], 0.005) << "pod " << j << ": the run's own score";
    }
    if (vehicle_missed != replay_missed) {
      std::printf("the vehicle missed %llu frames, the recorder %llu: the replay is another run\n%s",
                  vehicle_missed, replay_missed, text.c_str());
      return;
    }
    // The replay prints two decimals (0.01 apart by rounding alone), and the offline run
    // reproduces the vehicle's gate and estimator but not its loop's timing around them:
    // 0.03 deg allows both and stays far below an estimator change worth catching.
    for (std::size_t j = 0; j < 3; ++j)
      EXPECT_NEAR(replayed[j], recorded[j], 0.03) << "pod " << j << "\n" << text;
  }
  fs::path out_;
};

TEST_F(ClosedLoopOverDds, Step40OverRoverSimMatchesTheInProcessSimulator) {
  LiveRunOptions o;
  o.course = "step40";
  o.seed = 1;
  o.distance_m = 4.5;  // all three pods over the 0.40 m step
  o.plant = "sim";
  const LiveRunResult in_process = Run(o);
  o.plant = "dds";
  o.record_plant = true;  // for the replay below
  const LiveRunResult over_dds = Run(o);
  ExpectComplete(in_process);
  ExpectComplete(over_dds);
  for (const LiveRunResult* r : {&in_process, &over_dds}) {
    EXPECT_GE(r->score.travelled_m(), 4.5);
    EXPECT_LE(r->score.worst_gamma_rms_deg(), 3.0);  // the in-process target
    // A margin below the 95 % target, which is the benchmark's (docs/BENCHMARKS.md).
    EXPECT_GE(r->score.no_slip_share(), 0.93);
  }
  // Two live runs of the same seed are not the same run: the riser contacts fall at
  // other phases of the control cycle (docs/BENCHMARKS.md "Closed loop over rover-sim"),
  // so the per-seed comparison is the benchmark's.
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(over_dds.score.gamma.rms_deg[j], in_process.score.gamma.rms_deg[j], 1.0) << "pod " << j;
  }
  // The plant's counters: every frame the vehicle took came through the gate.
  EXPECT_NE(over_dds.vehicle_log.find("plant dds"), std::string::npos);
  ExpectTheReplayReproducesTheRun(over_dds);
  // The operator assistance on both plants (docs/ASSIST.md): the central and the rear
  // pod's riser each announced a second before that pod meets it, the margin a second
  // ahead within 10 % of the one at contact, at the prediction's 5 Hz.
  for (const LiveRunResult* r : {&in_process, &over_dds}) {
    const PredictionScore p = ScorePredictions(r->recording);
    std::printf("%s\n", p.Describe().c_str());
    EXPECT_EQ(p.undecodable, 0u);
    EXPECT_GE(p.valid_rate_hz, 4.5);
    EXPECT_GE(p.valid, 50u);                           // 10 s and more of the drive
    ASSERT_EQ(p.contacts.size(), 2u) << p.Describe();  // the central pod's, then the rear pod's
    EXPECT_EQ(p.contacts[0].pod, 0);
    EXPECT_EQ(p.contacts[1].pod, 2);
    for (const PredictionScore::Contact& c : p.contacts) {
      EXPECT_GE(c.lead_s, 1.0) << p.Describe();
      EXPECT_NEAR(c.height_m, 0.40, 0.03) << p.Describe();
      EXPECT_LE(c.MarginError(), 0.10) << p.Describe();
    }
  }
  // A failed run on a CI machine leaves nothing else behind: the vehicle's own account.
  if (HasFailure()) std::printf("---- rover-vehicle over rover-sim ----\n%s\n", over_dds.vehicle_log.c_str());
}

TEST_F(ClosedLoopOverDds, SpeedAssistanceStopsShortOfTippingOverRoverSim) {
  // The side slope near tipping (40 deg of roll) with speed assistance on: the vehicle
  // stops on its prediction, over real drivers as in process (assist_closed_loop_test),
  // while the commander still asks for 0.3 m/s; the truth, from the recording, says how
  // close it came.
  LiveRunOptions o;
  o.plant = "dds";
  o.course = "sidetip";
  o.seed = 1;
  o.distance_m = 6.5;  // over the slope and down again, were it not stopped
  o.timeout_s = 22.0;
  o.vehicle_args = {"--speed-assist"};
  const LiveRunResult r = Run(o);
  ExpectComplete(r);
  std::printf(
      "least true stability %.3f at course x %.2f m; last driving state: mode %d '%s', wheels %.3f rad/s\n",
      r.score.min_true_stability, r.score.min_true_stability_course_x_m, r.score.last_driving_mode,
      r.score.last_driving_detail.c_str(), r.score.last_driving_wheel_command_radps);
  EXPECT_GT(r.score.travelled_m(), 1.5);  // it drove onto the slope first
  EXPECT_LT(r.score.travelled_m(), 6.5);
  EXPECT_GT(r.score.min_true_stability, 0.25);  // [assist] stability_critical
  EXPECT_EQ(r.score.last_driving_mode, static_cast<int>(msg::MODE_DEGRADED));
  EXPECT_NE(r.score.last_driving_detail.find("speed assistance"), std::string::npos);
  EXPECT_LT(r.score.last_driving_wheel_command_radps, 0.01);  // standing, not spinning
}

TEST_F(ClosedLoopOverDds,
       SpeedAssistanceStopsBeforeTheCentralPodMeetsARiserTheRearPodCannotClimbOverRoverSim) {
  // step30 (docs/TERRAIN.md): rover-sim's plant stalls a rear pod at the 0.30 m riser
  // (eq. 11 says it cannot climb it). With speed assistance the vehicle says so and stops before its
  // central pod meets the riser, over real drivers as in process (assist_closed_loop_test),
  // while the commander still asks to go on. At 0.2 m/s: the verdict comes only once the
  // front pod is over the riser's top, just before the central pod's foot (docs/ASSIST.md
  // "What limits it"), and the room left must hold a loaded machine's prediction delay.
  LiveRunOptions o;
  o.plant = "dds";
  o.course = "step30";
  o.seed = 1;
  o.vx_mps = 0.2;
  o.distance_m = 4.5;  // all three pods over the riser, were it not stopped
  o.timeout_s = 22.0;
  o.vehicle_args = {"--speed-assist"};
  const LiveRunResult r = Run(o);
  ExpectComplete(r);
  const PredictionScore p = ScorePredictions(r.recording);
  std::printf("travelled %.3f m; last driving state: mode %d '%s', wheels %.3f rad/s\n%s\n",
              r.score.travelled_m(), r.score.last_driving_mode, r.score.last_driving_detail.c_str(),
              r.score.last_driving_wheel_command_radps, p.Describe().c_str());
  EXPECT_NE(r.vehicle_log.find("warning rear pod meets a 0."), std::string::npos) << r.vehicle_log;
  EXPECT_NE(r.vehicle_log.find("(cannot climb)"), std::string::npos) << r.vehicle_log;
  // The front pod went up (its wheels meet the face after 0.71 m), the central axle
  // stopped short of the riser's foot (1.26 m).
  EXPECT_GT(r.score.travelled_m(), 0.9);
  EXPECT_LT(r.score.travelled_m(), 1.26);
  EXPECT_TRUE(p.contacts.empty()) << p.Describe();
  EXPECT_EQ(r.score.last_driving_mode, static_cast<int>(msg::MODE_DEGRADED));
  EXPECT_NE(r.score.last_driving_detail.find("a riser a pod cannot climb"), std::string::npos);
  EXPECT_LT(r.score.last_driving_wheel_command_radps, 0.01);  // standing, not spinning
}

// IMUs out of the box over real drivers (docs/SENSORS.md): rover-sim with the datasheet
// IMU model, calibrated once by the procedure with the half turn over the driver
// contract (the vehicle turns rover-sim's rover on the spot), then another power-up
// (another seed: other turn-on offsets) driving step40 with the file. The in-process
// figures are estimator_ClosedLoop.TheCalibrationFileWithTheTurnTakesOutTheAccelerometerOffsets.
TEST_F(ClosedLoopOverDds, DatasheetImusCalibratedWithTheTurnAndTheDriveOverRoverSim) {
  fs::create_directories(out_);
  const std::string file = (out_ / "imu_calibration.toml").string();
  const std::string d = std::to_string(FreshDomainId());
  ProcessOptions sim_log;
  sim_log.log_path = (out_ / "calibrate_sim.log").string();
  auto sim = Process::Start({ROVER_SIM_APP_BIN, "--domain", d, "--course", "flat", "--seed", "2", "--imu",
                             "datasheet", "--no-joint-encoders"},
                            sim_log);
  ASSERT_TRUE(sim);
  ProcessOptions vehicle_log;
  vehicle_log.log_path = (out_ / "calibrate_vehicle.log").string();
  auto vehicle = Process::Start({ROVER_VEHICLE_BIN, "--domain", d, "--plant", "dds", "--calibrate", file,
                                 "--calibrate-turn", "--calibrate-drive", "--calibrate-s", "3"},
                                vehicle_log);
  ASSERT_TRUE(vehicle);
  const auto code = vehicle->Wait(std::chrono::seconds(90));
  sim->Stop();
  ASSERT_TRUE(code.has_value() && *code == 0) << vehicle->LogTail() << sim->LogTail();
  EXPECT_NE(ReadFile(vehicle_log.log_path).find("turned 18"), std::string::npos) << vehicle->LogTail();
  const std::string written = ReadFile(file);
  EXPECT_NE(written.find("half a turn"), std::string::npos) << written;
  EXPECT_NE(written.find("straight forward and back"), std::string::npos) << written;
  EXPECT_NE(written.find("yaw_alignment_rad"), std::string::npos) << written;

  LiveRunOptions o;
  o.plant = "dds";
  o.course = "step40";
  o.seed = 1;
  o.distance_m = 4.5;
  o.sim_args = {"--imu", "datasheet"};
  o.imu_calibration_file = file;
  const LiveRunResult r = Run(o);
  ExpectComplete(r);
  EXPECT_GE(r.score.travelled_m(), 4.5);
  EXPECT_LE(r.score.worst_gamma_rms_deg(), 3.0);  // the calibrated IMUs' target
  EXPECT_GE(r.score.no_slip_share(), 0.93);
  // The odometry turns with the calibrated body gyro, not the raw one (1 deg/s off).
  EXPECT_LE(std::abs(r.score.heading_error_deg), 1.0);
  EXPECT_LE(r.score.position_error_m, 0.02 * r.score.path_m);
}

class PoseOverRoverSim : public ClosedLoopOverDds, public ::testing::WithParamInterface<const char*> {};

TEST_P(PoseOverRoverSim, IsTheVehiclesOwnOdometryWithin2PercentOfThePath) {
  // 10 m on rover-sim (on ramp15: up the 15 deg ramp and on over its top): the pose on
  // rt/rover/state is the vehicle's odometry, never the truth, and it stays within 2 %
  // of the path and 2 deg of heading of the truth.
  LiveRunOptions o;
  o.plant = "dds";
  o.course = GetParam();
  o.seed = 2;
  o.distance_m = 10.0;
  o.timeout_s = 90.0;
  const LiveRunResult r = Run(o);
  ExpectComplete(r);
  EXPECT_GE(r.score.path_m, 10.0);
  EXPECT_GT(r.score.odometry_displacement_m[0], 9.5);  // the odometry moved with the rover
  EXPECT_LE(r.score.position_error_m, 0.02 * r.score.path_m);
  EXPECT_LE(std::abs(r.score.heading_error_deg), 2.0);
}

INSTANTIATE_TEST_SUITE_P(Courses, PoseOverRoverSim, ::testing::Values("flat", "ramp15"));

}  // namespace
}  // namespace rover::testing
