// The vehicle's control cycle over the simulator plant, with an injected clock:
// commands drive the simulated rover, a stop makes the wheels stop, an e-stop
// zeroes them in the same cycle.
#include "rover/vehicle/cycle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rover/vehicle/estimator_source.hpp"
#include "rover/common/units.hpp"
#include "sim_vehicle_fixture.hpp"

namespace rover::vehicle {
namespace {

class CycleTest : public SimVehicleTest {
 protected:
  // dx_tol [m], wheel_tol [rad/s]: tight with the true configuration, looser with
  // the estimate (IMU noise and bias leave its angles a fraction of a degree off).
  void DriveForwardAndCheck(double dx_tol, double wheel_tol);
};

TEST_F(CycleTest, CommandedForwardSpeedMovesTheSimulatedRover) {
  Make(/*truth=*/true);
  DriveForwardAndCheck(0.02, 0.02);
}

TEST_F(CycleTest, ClosedLoopWithTheEstimatorFollowsTheCommandFromRest) {
  Make(/*truth=*/false);
  DriveForwardAndCheck(0.05, 0.04);
}

void CycleTest::DriveForwardAndCheck(double dx_tol, double wheel_tol) {
  // The estimator first calibrates its IMUs at rest (StandsWhileTheImusCalibrateAndSaysSo).
  for (int i = 0; i < 1000 && !cycle_->output().estimate.valid; ++i) Tick();
  const double x0 = plant_->Truth()->X_WB.translation().x();
  for (int i = 0; i < 300; ++i) {
    cycle_->controller().OnCommand(Cmd(0.3));
    Tick();
  }
  CycleOutput out = cycle_->output();
  ComputeMonitoring(config_, &out);  // what the state-publishing thread adds
  EXPECT_EQ(out.control.mode, control::Mode::kDriving);
  // 3 s at 0.3 m/s after a 0.375 s ramp at 0.8 m/s^2: 0.3 * (3 - 0.375 / 2) = 0.84 m.
  const double dx = plant_->Truth()->X_WB.translation().x() - x0;
  EXPECT_NEAR(dx, 0.84375, dx_tol);
  // The forward model on measured wheel rates sees the same speed, with little slip.
  EXPECT_NEAR(out.forward.V_WB_B.linear().x(), 0.3, 0.01);
  EXPECT_LT(out.forward.residual_norm, 0.01);
  // Flat ground: all six wheels turn at v / R.
  for (int w = 0; w < 6; ++w) EXPECT_NEAR(out.wheel_command_radps[w], 0.3 / 0.24, wheel_tol);
}

TEST_F(CycleTest, WatchdogStopsTheWheelsAfterTheCommandTimeout) {
  Make(/*truth=*/true);
  for (int i = 0; i < 100; ++i) {
    cycle_->controller().OnCommand(Cmd(0.3));
    Tick();
  }
  int cycles_to_zero = 0;
  while (Tick().wheel_command_radps.norm() > 0.0 && cycles_to_zero < 100) ++cycles_to_zero;
  // cmd_timeout 0.25 s = 25 cycles, then at most 2 cycles of stop ramp.
  const int timeout_cycles = static_cast<int>(std::lround(config_.control.cmd_timeout_s / kDt));
  ASSERT_EQ(timeout_cycles, 25);
  EXPECT_LE(cycles_to_zero, timeout_cycles + 2);
  EXPECT_GE(cycles_to_zero, timeout_cycles - 1);
  EXPECT_EQ(cycle_->output().control.mode, control::Mode::kStoppedNoCommand);
}

TEST_F(CycleTest, EstopZeroesTheWheelsInTheSameCycle) {
  Make(/*truth=*/true);
  for (int i = 0; i < 100; ++i) {
    cycle_->controller().OnCommand(Cmd(0.3, 0.2));
    Tick();
  }
  ASSERT_GT(cycle_->output().wheel_command_radps.norm(), 1.0);
  cycle_->controller().OnEmergencyStop(TestEstop(config_, clock_, 1, /*engaged=*/true));
  cycle_->controller().OnCommand(Cmd(0.3, 0.2));
  const auto& out = Tick();
  EXPECT_EQ(out.control.mode, control::Mode::kEstop);
  EXPECT_FALSE(out.wheels_enabled);
  EXPECT_EQ(out.wheel_command_radps.norm(), 0.0);
}

TEST_F(CycleTest, AnUnhealthyPlantNeverGetsMotion) {
  Make(/*truth=*/true);
  cycle_->controller().OnCommand(Cmd(0.3));
  clock_.AdvanceS(kDt);
  const auto& out = cycle_->Compute(kDt, hw::Health::Fault("plant: sensor frames stale"));
  EXPECT_FALSE(out.wheels_enabled);
  EXPECT_EQ(out.wheel_command_radps.norm(), 0.0);
  EXPECT_EQ(out.control.mode, control::Mode::kStopped);
  EXPECT_STREQ(out.control.detail, "plant: sensor frames stale");
}

// A configuration source whose gamma uncertainty the test sets.
class ScriptedSource final : public ConfigurationSource {
 public:
  ScriptedSource() { estimate_.valid = true; }
  void Update(const hw::SensorFrame& /*frame*/) override {}
  [[nodiscard]] const ConfigurationEstimate& Estimate() const override { return estimate_; }
  ConfigurationEstimate estimate_;
};

// An uncertain estimate (largest gamma sigma above 10 deg) drives degraded (limits x
// the uncertain scale), with hysteresis: it stays degraded until the sigma is below 5 deg, then for
// degraded_hold_s; the mode changes once per transition, not per cycle.
TEST(CycleUncertainty, UncertainEstimateDegradesWithHysteresis) {
  VehicleConfig config = TestVehicleConfig();
  config.estimate_uncertain_enter_rad = rover::DegToRad(10.0);  // not the default 12 / 8 deg
  config.estimate_uncertain_exit_rad = rover::DegToRad(5.0);
  config.control.degraded_limit_scale = 0.3;
  config.control.uncertain_limit_scale = 0.2;  // its own scale, not the singular one
  config.control.degraded_hold_s = 0.3;
  ManualClock clock;
  auto src = std::make_unique<ScriptedSource>();
  ScriptedSource* source = src.get();
  VehicleCycle cycle(config, clock, std::move(src));
  uint64_t seq = 0;
  auto tick = [&](double sigma_deg) {
    source->estimate_.gamma_sigma_rad = {0.0, rover::DegToRad(sigma_deg), 0.0};
    cycle.controller().OnCommand(TestCommand(config, clock, ++seq, 0.6));
    clock.AdvanceS(kDt);
    return cycle.Compute(kDt, hw::Health::Ok()).control;
  };
  for (int i = 0; i < 200; ++i) tick(2.0);
  EXPECT_EQ(tick(2.0).mode, control::Mode::kDriving);
  EXPECT_NEAR(tick(2.0).limited[model::kVx], 0.6, 1e-9);
  int transitions = 0;
  control::Mode last = control::Mode::kDriving;
  auto count = [&](const control::ControlOutput& o) {
    if (o.mode != last) ++transitions;
    last = o.mode;
    return o;
  };
  const control::ControlOutput up = count(tick(12.0));
  EXPECT_EQ(up.mode, control::Mode::kDegraded);
  EXPECT_STREQ(up.detail, "configuration estimate uncertain: limits scaled down");
  EXPECT_TRUE(cycle.uncertain());
  // Between the thresholds, flickering: stays degraded, no new transitions.
  for (int i = 0; i < 100; ++i) count(tick(i % 2 == 0 ? 7.0 : 11.0));
  EXPECT_TRUE(cycle.uncertain());
  EXPECT_EQ(last, control::Mode::kDegraded);
  // vx max 1.0 x the uncertain scale 0.2 (decelerating at 1.5 m/s^2 from 0.6 m/s: 0.27 s).
  for (int i = 0; i < 30; ++i) count(tick(7.0));
  EXPECT_NEAR(tick(7.0).limited[model::kVx], 0.2 * 1.0, 1e-9);
  // Below the exit threshold: after the hold it drives at full limits again.
  for (int i = 0; i < 100; ++i) count(tick(4.0));
  EXPECT_FALSE(cycle.uncertain());
  EXPECT_EQ(last, control::Mode::kDriving);
  EXPECT_EQ(transitions, 2);
}

// Without a valid estimate the vehicle stands ("waiting for sensor data") whatever the
// sigma says (an estimator that has not started reports its start-up sigma, ~29 deg):
// the default thresholds (12 / 8 deg) do not turn that into DEGRADED, and a valid
// estimate with that sigma does.
TEST(CycleUncertainty, OnlyAValidEstimateIsJudgedUncertain) {
  const VehicleConfig config = TestVehicleConfig();
  ASSERT_GT(config.estimate_uncertain_enter_rad, 0.0);  // on by default
  ManualClock clock;
  auto src = std::make_unique<ScriptedSource>();
  ScriptedSource* source = src.get();
  VehicleCycle cycle(config, clock, std::move(src));
  source->estimate_.valid = false;
  source->estimate_.gamma_sigma_rad = {0.5, 0.5, 0.5};
  uint64_t seq = 0;
  for (int i = 0; i < 10; ++i) {
    cycle.controller().OnCommand(TestCommand(config, clock, ++seq, 0.3));
    clock.AdvanceS(kDt);
    const CycleOutput& out = cycle.Compute(kDt, hw::Health::Ok());
    EXPECT_FALSE(out.estimate_uncertain);
    EXPECT_FALSE(out.wheels_enabled);
    EXPECT_EQ(out.control.mode, control::Mode::kStopped);
    EXPECT_STREQ(out.control.detail, "waiting for sensor data");
  }
  source->estimate_.valid = true;
  cycle.controller().OnCommand(TestCommand(config, clock, ++seq, 0.3));
  clock.AdvanceS(kDt);
  const CycleOutput& out = cycle.Compute(kDt, hw::Health::Ok());
  EXPECT_TRUE(out.estimate_uncertain);
  EXPECT_EQ(out.control.mode, control::Mode::kDegraded);
}

// At start the vehicle stands while it calibrates its IMUs, saying so, however it is
// commanded; then it drives.
TEST_F(SimVehicleTest, StandsWhileTheImusCalibrateAndSaysSo) {
  ASSERT_GT(config_.imu.startup_calibration_s, 0.0);
  Make(false);
  int calibrating = 0;
  for (int i = 0; i < 300; ++i) {
    cycle_->controller().OnCommand(Cmd(0.3));
    const CycleOutput& out = Tick();
    if (out.estimate.valid) continue;
    ++calibrating;
    EXPECT_FALSE(out.wheels_enabled);
    EXPECT_EQ(out.control.mode, control::Mode::kStopped);
    EXPECT_STREQ(out.control.detail, "calibrating the IMUs: keep the rover still");
  }
  EXPECT_NEAR(calibrating * kDt, config_.imu.startup_calibration_s, 3.0 * kDt);
  EXPECT_GT(plant_->Truth()->v_WO_B.x(), 0.25);  // driving after it
}

// Standing still after the calibration, the measured twist (the forward model on the
// measured wheel rates) is quiet: p99 of its speed and turn rate within 0.01 m/s and
// 0.01 rad/s over 3 s, on the simulator's IMUs and encoders as configured.
TEST_F(SimVehicleTest, TheMeasuredTwistIsQuietAtRest) {
  Make(false, "ramp15");
  for (int i = 0; i < 1000 && !cycle_->output().estimate.valid; ++i) Tick();
  std::vector<double> speed;
  std::vector<double> turn;
  for (int i = 0; i < 300; ++i) {
    CycleOutput out = Tick();
    ComputeMonitoring(config_, &out);
    speed.push_back(out.forward.V_WB_B.linear().norm());
    turn.push_back(out.forward.V_WB_B.angular().norm());
  }
  std::sort(speed.begin(), speed.end());
  std::sort(turn.begin(), turn.end());
  const std::size_t p99 = speed.size() * 99 / 100;
  std::printf("at rest: measured twist p99 %.4f m/s, %.4f rad/s\n", speed[p99], turn[p99]);
  EXPECT_LE(speed[p99], 0.01);
  EXPECT_LE(turn[p99], 0.01);
}

// The odometry's heading integrates the body IMU's rate as the estimator sees it: its
// offsets out and its mounting undone, not as the driver read it (a BMI088's raw
// zero-rate offset, up to 1 deg/s, turns the odometry by a degree per second).
TEST(CycleBodyRate, IsTheCalibratedBodyImuRate) {
  VehicleConfig config = TestVehicleConfig();
  config.imu.startup_calibration_s = 0.0;
  hw::ImuMounting& m = config.imu.calibration.mounting[0];
  m.rpy_FI_rad = {0.0, 0.0, kPi / 2.0};  // turned 90 deg in yaw
  const Eigen::Vector3d bias_I{0.02, -0.01, 0.0175};
  config.imu.calibration.gyro_bias_I_radps[0] = bias_I;
  ManualClock clock;
  VehicleCycle cycle(config, clock, MakeEstimatorSource(config));
  const Eigen::Vector3d w_B{0.01, -0.02, 0.3};
  hw::SensorFrame f;
  f.seq = 1;
  f.dt_s = 0.005;
  f.body_imu.valid = true;
  f.body_imu.gyro_radps = m.R_FI().transpose() * w_B + bias_I;
  f.body_imu.accel_mps2 = m.R_FI().transpose() * Eigen::Vector3d(0.0, 0.0, 9.8);
  const CycleOutput& out = cycle.Observe({f});
  ASSERT_TRUE(out.body_gyro_valid);
  EXPECT_LT((out.body_gyro_radps - w_B).norm(), 1e-12);
  // A frame without a body IMU keeps the newest valid rate.
  f.seq = 2;
  f.body_imu.valid = false;
  EXPECT_LT((cycle.Observe({f}).body_gyro_radps - w_B).norm(), 1e-12);
}

// The cache warm-up before a deadline (VehicleCycle::Rehearse) must change nothing: two
// identical vehicles on identical plants (same seed, course with a step, so the
// estimator's contact observer and the model's ground-following turn are exercised),
// one rehearsing before every cycle, give bit-identical wheel commands and estimates.
TEST(CycleRehearse, ChangesNoOutputBitForBit) {
  const VehicleConfig config = TestVehicleConfig();
  ManualClock clock_a, clock_b;
  const sim::SimOptions sim = TestSimOptions(config, "step40", 5);
  sim::SimPlant plant_a(sim, config.loop_rate_hz, config.sim.rate_hz);
  sim::SimPlant plant_b(sim, config.loop_rate_hz, config.sim.rate_hz);
  VehicleCycle a(config, clock_a, MakeEstimatorSource(config));
  VehicleCycle b(config, clock_b, MakeEstimatorSource(config));
  std::vector<hw::SensorFrame> frames;
  auto tick = [&](VehicleCycle& c, sim::SimPlant& p, ManualClock& clk, bool rehearse, uint64_t seq) {
    c.controller().OnCommand(TestCommand(config, clk, seq, 0.3));
    if (rehearse) c.Rehearse();
    clk.AdvanceS(kDt);
    const auto& out = c.Compute(kDt, hw::Health::Ok());
    EXPECT_TRUE(p.Apply(out.wheel_command_radps, out.wheels_enabled, kDt).ok());
    frames.clear();
    p.TakeSensorFrames(&frames);
    return c.Observe(frames);
  };
  int moving = 0;
  for (uint64_t k = 1; k <= 800; ++k) {
    const CycleOutput& oa = tick(a, plant_a, clock_a, /*rehearse=*/false, k);
    const CycleOutput& ob = tick(b, plant_b, clock_b, /*rehearse=*/true, k);
    ASSERT_EQ(oa.wheel_command_radps, ob.wheel_command_radps) << "cycle " << k;
    ASSERT_EQ(oa.estimate.config.gamma0_rad, ob.estimate.config.gamma0_rad) << "cycle " << k;
    ASSERT_EQ(oa.estimate.front.gamma_rad, ob.estimate.front.gamma_rad) << "cycle " << k;
    ASSERT_EQ(oa.estimate.rear.alpha_rad, ob.estimate.rear.alpha_rad) << "cycle " << k;
    if (oa.wheel_command_radps.norm() > 1.0) ++moving;
  }
  EXPECT_GT(moving, 600);
  // 8 s at 0.3 m/s from x = 1: the front pod has met the riser at 1.7 m.
  EXPECT_GT(plant_a.Truth()->course_x_m, 2.5);
}

}  // namespace
}  // namespace rover::vehicle
