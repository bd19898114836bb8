// What the vehicle does when its drivers misbehave (docs/DRIVERS.md "What the vehicle
// does with each fault"): rover-vehicle --plant dds over rover-sim with each of
// rover-sim's faults (docs/SIM.md), or a driver that dies or speaks for another vehicle,
// while test_commander drives at 0.3 m/s. Read back from the recording of the plant
// interface: the frames the drivers sent, the setpoints the vehicle sent them, and the
// vehicle's frame-gate counters on rt/rover/diagnostics.
#include <csignal>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <limits>
#include <filesystem>
#include <string>
#include <thread>

#include "live_run.hpp"
#include "process.hpp"

namespace rover::testing {
namespace {

namespace fs = std::filesystem;

/// The sensor timeout of config/vehicle.toml (dds_plant.sensor_timeout_s), plus a loop
/// period and delivery: by then every setpoint must be zero.
constexpr double kZeroWithinS = 0.1 + 0.05;
constexpr int64_t kNsPerS = 1000000000;

class DriverFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() / ("roverlink_driver_faults_" + std::to_string(::getpid()));
    fs::remove_all(out_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(out_);
  }
  // Drives for `drive_s` with rover-sim's `sim_args`; the recording's plant stream.
  PlantStream Drive(std::vector<std::string> sim_args, double drive_s = 8.0,
                    std::function<void(Process* sim, Process* vehicle)> during = nullptr,
                    double during_after_s = 0.0) {
    LiveRunOptions o;
    o.plant = "dds";
    o.course = "flat";
    o.seed = 4;
    o.distance_m = 1e9;
    o.timeout_s = drive_s;
    o.sim_args = std::move(sim_args);
    o.record_plant = true;
    o.during_drive = std::move(during);
    o.during_drive_after_s = during_after_s;
    o.domain = FreshDomainId();
    o.out_dir = out_.string();
    const LiveBinaries binaries{ROVER_VEHICLE_BIN, ROVER_SIM_APP_BIN, ROVER_BRIDGE_BIN,
                                ROVER_TEST_COMMANDER_BIN};
    run_ = RunClosedLoop(binaries, o);
    EXPECT_TRUE(run_.ok) << run_.error;
    PlantStream stream = ReadPlantStream(run_.recording);
    std::printf("%zu frames, %zu setpoints; %s\n", stream.frames.size(), stream.setpoints.size(),
                run_.score.Describe().c_str());
    for (const auto& [key, value] : stream.last_diagnostics)
      std::printf("  %s = %s\n", key.c_str(), value.c_str());
    return stream;
  }
  // Every setpoint received in [t0_ns, t1_ns) is a brake; at least `min_count` of them.
  static void ExpectBrakingBetween(const PlantStream& s, int64_t t0_ns, int64_t t1_ns,
                                   std::size_t min_count) {
    std::size_t count = 0;
    for (const auto& sp : s.setpoints) {
      if (sp.log_time_ns < t0_ns || sp.log_time_ns >= t1_ns) continue;
      ++count;
      EXPECT_TRUE(sp.zero() && !sp.enable)
          << "a setpoint " << static_cast<double>(sp.log_time_ns - t0_ns) / 1e6 << " ms in";
    }
    EXPECT_GE(count, min_count);
  }
  static std::size_t Enabled(const PlantStream& s, int64_t from_ns) {
    std::size_t n = 0;
    for (const auto& sp : s.setpoints) n += sp.log_time_ns >= from_ns && sp.enable && !sp.zero() ? 1 : 0;
    return n;
  }
  static void ExpectFiniteSetpoints(const PlantStream& s) {
    for (const auto& sp : s.setpoints) ASSERT_TRUE(sp.finite());
  }
  // After a pause the rover drove on with its velocity never lost, its odometry on the
  // truth and its wheels rolling.
  void ExpectDroveOnAsIfNoPause(const PlantStream& s) const {
    EXPECT_EQ(s.Counter("estimator_inertial_restarts"), 0u) << "the velocity was never lost";
    EXPECT_GE(run_.score.travelled_m(), 2.0);
    EXPECT_LE(run_.score.position_error_m, 0.01 * run_.score.path_m);
    EXPECT_GE(run_.score.no_slip_share(), 0.97);
  }
  fs::path out_;
  LiveRunResult run_;
};

TEST_F(DriverFaults, JitterDropsDuplicatesAndReorderingAreCountedAndTheRoverDrives) {
  const PlantStream s = Drive({"--fault-jitter-s", "0.002", "--fault-drop", "0.01", "--fault-duplicate",
                               "0.02", "--fault-reorder", "0.02"});
  ExpectFiniteSetpoints(s);
  EXPECT_GE(run_.score.travelled_m(), 1.0);
  EXPECT_GT(s.Counter("plant_frames_rejected_old_seq"), 10u);  // duplicates and late frames
  EXPECT_GT(s.Counter("plant_frames_missed"), 5u);             // drops
  // Every frame after a gap takes its IMU increments from rover-sim's integrals.
  EXPECT_GT(s.Counter("plant_frames_gaps_bridged"), 5u);
  EXPECT_EQ(s.Counter("plant_frames_rejected_nonfinite"), 0u);
  EXPECT_EQ(s.Counter("plant_frames_clock_steps"), 0u);
  EXPECT_EQ(run_.score.nan_wheel_commands, 0u);
}

TEST_F(DriverFaults, AStalledDriverBringsTheWheelsToZeroWithinTheSensorTimeoutAndDrivesAfter) {
  const PlantStream s = Drive({"--fault-stall-at", "5", "--fault-stall-for", "1.0"}, 10.0);
  ExpectFiniteSetpoints(s);
  // The stall: the longest silence between two frames the recorder received.
  std::size_t at = 0;
  int64_t longest_ns = 0;
  for (std::size_t i = 1; i < s.frames.size(); ++i) {
    const int64_t gap_ns = s.frames[i].log_time_ns - s.frames[i - 1].log_time_ns;
    if (gap_ns > longest_ns) {
      longest_ns = gap_ns;
      at = i;
    }
  }
  ASSERT_GT(at, 0u);
  const int64_t silent_from = s.frames[at - 1].log_time_ns;
  const int64_t silent_to = s.frames[at].log_time_ns;
  ASSERT_GT(silent_to - silent_from, kNsPerS / 2);
  ExpectBrakingBetween(s, silent_from + static_cast<int64_t>(kZeroWithinS * kNsPerS), silent_to, 50);
  EXPECT_GT(Enabled(s, silent_to), 50u) << "the vehicle drives again when the frames are back";
  EXPECT_GE(s.Counter("plant_frames_gaps_clamped"), 1u);
}

TEST_F(DriverFaults, FramesWithNanReadingsAreRejectedCountedAndStopTheWheels) {
  const PlantStream s = Drive({"--fault-invalid-imu", "body", "--fault-invalid-imu-at", "5",
                               "--fault-invalid-imu-for", "1.0", "--fault-imu-nan"},
                              9.0);
  ExpectFiniteSetpoints(s);
  int64_t first_nan = -1, last_nan = -1;
  std::size_t nan_frames = 0;
  for (const auto& f : s.frames) {
    if (f.finite) continue;
    ++nan_frames;
    if (first_nan < 0) first_nan = f.log_time_ns;
    last_nan = f.log_time_ns;
  }
  ASSERT_GT(nan_frames, 150u);
  EXPECT_GE(s.Counter("plant_frames_rejected_nonfinite"), nan_frames);
  ExpectBrakingBetween(s, first_nan + static_cast<int64_t>(kZeroWithinS * kNsPerS), last_nan, 50);
  EXPECT_EQ(run_.score.nan_wheel_commands, 0u);
  EXPECT_GT(Enabled(s, last_nan), 50u);
}

TEST_F(DriverFaults, AnImuMarkedInvalidIsDrivenThrough) {
  const PlantStream s = Drive(
      {"--fault-invalid-imu", "front", "--fault-invalid-imu-at", "4", "--fault-invalid-imu-for", "1.0"});
  ExpectFiniteSetpoints(s);
  EXPECT_EQ(s.Counter("plant_frames_rejected_nonfinite"), 0u);
  EXPECT_GE(run_.score.travelled_m(), 1.5);
  EXPECT_LE(run_.score.worst_gamma_rms_deg(), 3.0);
}

TEST_F(DriverFaults, AStuckEncoderNeverMakesACommandNonFinite) {
  const PlantStream s = Drive({"--fault-stuck-encoder", "2", "--fault-stuck-at", "4"});
  ExpectFiniteSetpoints(s);
  EXPECT_EQ(run_.score.nan_wheel_commands, 0u);
  EXPECT_GE(run_.score.travelled_m(), 1.0);
}

TEST_F(DriverFaults, AClockStepIsCountedAndTheRoverDrivesOn) {
  const PlantStream s = Drive({"--fault-clock-step-at", "4", "--fault-clock-step-s", "-3"});
  ExpectFiniteSetpoints(s);
  EXPECT_GE(s.Counter("plant_frames_clock_steps"), 1u);  // the step; a late sample is none
  EXPECT_EQ(s.Counter("plant_frames_rejected_old_seq"), 0u);
  EXPECT_GE(run_.score.travelled_m(), 1.5);
  EXPECT_LE(run_.score.worst_gamma_rms_deg(), 3.0);
}

TEST_F(DriverFaults, ADriverThatDiesStopsTheWheelsWithinTheSensorTimeout) {
  const PlantStream s = Drive(
      {}, 8.0, [](Process* sim, Process*) { sim->Signal(SIGKILL); }, 4.0);
  ExpectFiniteSetpoints(s);
  ASSERT_FALSE(s.frames.empty());
  const int64_t last_frame = s.frames.back().log_time_ns;
  ExpectBrakingBetween(s, last_frame + static_cast<int64_t>(kZeroWithinS * kNsPerS),
                       std::numeric_limits<int64_t>::max(), 100);
  EXPECT_GT(Enabled(s, 0), 100u) << "it drove before";
}

// Stops `p` for 0.9 s, what an overloaded machine does to a process.
void Pause(Process* p) {
  p->Signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(900));
  p->Signal(SIGCONT);
}

TEST_F(DriverFaults, ADriverProcessStoppedForASecondLosesNeitherTheVelocityNorThePose) {
  // On waking rover-sim steps the pause at once and sends it as one frame, seq + 1 with
  // its stamp 0.9 s on, which the vehicle takes for a clock step. The vehicle braked
  // meanwhile; it drives off again with its velocity started again from the wheels, not
  // integrated over a 5 ms stand-in (then every pod reads as slipping, and the odometry
  // loses ~0.3 m).
  const PlantStream s = Drive(
      {}, 10.0, [](Process* sim, Process*) { Pause(sim); }, 4.0);
  ExpectFiniteSetpoints(s);
  EXPECT_GE(s.Counter("plant_frames_clock_steps"), 1u) << "the frame after the pause";
  ExpectDroveOnAsIfNoPause(s);
}

TEST_F(DriverFaults, AVehicleProcessStoppedForASecondLosesNeitherTheVelocityNorThePose) {
  // rover-sim brakes on its setpoint timeout and runs on; the vehicle wakes to more
  // frames than it keeps, drops the oldest, and starts its velocity again from the
  // wheels at the first it keeps. Its odometry crosses the pause on the wheels' angles.
  const PlantStream s = Drive(
      {}, 10.0, [](Process*, Process* vehicle) { Pause(vehicle); }, 4.0);
  ExpectFiniteSetpoints(s);
  EXPECT_GE(s.Counter("plant_frames_overflowed"), 1u) << "the frames of the pause";
  ExpectDroveOnAsIfNoPause(s);
}

TEST_F(DriverFaults, ADriverForAnotherVehicleNeverMovesTheWheels) {
  const PlantStream s = Drive({"--vehicle-id", "rover2"}, 5.0);
  ExpectFiniteSetpoints(s);
  EXPECT_GT(s.Counter("plant_frames_other_vehicle"), 200u);
  EXPECT_EQ(s.Counter("plant_frames_accepted"), 0u);
  ExpectBrakingBetween(s, 0, std::numeric_limits<int64_t>::max(), 100);
}

}  // namespace
}  // namespace rover::testing
