// The vehicle's control cycle over the simulator plant, with an injected clock:
// commands drive the simulated rover, a stop makes the wheels stop, an e-stop
// zeroes them in the same cycle.
#include "rover/vehicle/cycle.hpp"

#include <gtest/gtest.h>

#include "estimator_source.hpp"
#include "rover/sim/terrain.hpp"
#include "rover/vehicle/plant.hpp"
#include "rover/common/units.hpp"

namespace rover::vehicle {
namespace {

constexpr double kDt = 0.01;

class CycleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::SimOptions sim;
    sim.geometry = config_.geometry;
    sim.course = *sim::BuiltinCourse("flat").course;
    sim.seed = 3;
    plant_ = std::make_unique<SimPlant>(sim, 100.0, 200.0);
  }
  void Make(bool truth) {
    std::unique_ptr<ConfigurationSource> source;
    if (truth) {
      source = std::make_unique<TruthConfigurationSource>(plant_->Truth());
    } else {
      source = MakeEstimatorSource(config_);
    }
    cycle_ = std::make_unique<VehicleCycle>(config_, clock_, std::move(source));
    // Prime the estimator with one plant step at rest.
    plant_->Apply(model::WheelRates::Zero(), false, kDt);
    std::vector<sim::SensorFrame> frames;
    plant_->TakeSensorFrames(&frames);
    cycle_->Observe(frames);
  }
  control::BodyTwistCommand Cmd(double vx, double wz = 0.0) {
    control::BodyTwistCommand c;
    c.vehicle_id = config_.vehicle_id;
    c.operator_id = "test";
    c.seq = ++seq_;
    c.stamp_ns = clock_.WallNs();
    c.twist[control::kVx] = vx;
    c.twist[control::kWz] = wz;
    c.enable = true;
    return c;
  }
  // dx_tol [m], wheel_tol [rad/s]: tight with the true configuration, looser with
  // the estimate (IMU noise and bias leave its angles a fraction of a degree off).
  void DriveForwardAndCheck(double dx_tol, double wheel_tol);
  const CycleOutput& Tick() {
    clock_.AdvanceS(kDt);
    const auto& out = cycle_->Compute(kDt, true, "");
    plant_->Apply(out.wheel_command_radps, out.wheels_enabled, kDt);
    std::vector<sim::SensorFrame> frames;
    plant_->TakeSensorFrames(&frames);
    return cycle_->Observe(frames);
  }

  VehicleConfig config_;
  ManualClock clock_;
  std::unique_ptr<SimPlant> plant_;
  std::unique_ptr<VehicleCycle> cycle_;
  uint64_t seq_ = 0;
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
  EXPECT_LE(cycles_to_zero, 27);
  EXPECT_GE(cycles_to_zero, 24);
  EXPECT_EQ(cycle_->output().control.mode, control::Mode::kStoppedNoCommand);
}

TEST_F(CycleTest, EstopZeroesTheWheelsInTheSameCycle) {
  Make(/*truth=*/true);
  for (int i = 0; i < 100; ++i) {
    cycle_->controller().OnCommand(Cmd(0.3, 0.2));
    Tick();
  }
  ASSERT_GT(cycle_->output().wheel_command_radps.norm(), 1.0);
  control::EmergencyStop e;
  e.vehicle_id = config_.vehicle_id;
  e.operator_id = "test";
  e.seq = 1;
  e.stamp_ns = clock_.WallNs();
  e.engaged = true;
  cycle_->controller().OnEmergencyStop(e);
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
  const auto& out = cycle_->Compute(kDt, false, "plant: sensor frames stale");
  EXPECT_FALSE(out.wheels_enabled);
  EXPECT_EQ(out.wheel_command_radps.norm(), 0.0);
  EXPECT_EQ(out.control.mode, control::Mode::kStopped);
  EXPECT_STREQ(out.control.detail, "plant: sensor frames stale");
}

// A configuration source whose gamma uncertainty the test sets.
class ScriptedSource final : public ConfigurationSource {
 public:
  ScriptedSource() { estimate_.valid = true; }
  void Update(const sim::SensorFrame& /*frame*/) override {}
  [[nodiscard]] const ConfigurationEstimate& Estimate() const override { return estimate_; }
  ConfigurationEstimate estimate_;
};

// An uncertain estimate (largest gamma sigma above 10 deg) drives degraded (limits x
// 0.3), with hysteresis: it stays degraded until the sigma is below 5 deg, then for
// degraded_hold_s; the mode changes once per transition, not per cycle.
TEST(CycleUncertainty, UncertainEstimateDegradesWithHysteresis) {
  VehicleConfig config;
  config.estimate_uncertain_enter_rad = rover::DegToRad(10.0);  // off by default
  ManualClock clock;
  auto src = std::make_unique<ScriptedSource>();
  ScriptedSource* source = src.get();
  VehicleCycle cycle(config, clock, std::move(src));
  uint64_t seq = 0;
  auto tick = [&](double sigma_deg) {
    source->estimate_.gamma_sigma_rad = {0.0, rover::DegToRad(sigma_deg), 0.0};
    control::BodyTwistCommand cmd;
    cmd.vehicle_id = config.vehicle_id;
    cmd.operator_id = "test";
    cmd.seq = ++seq;
    cmd.stamp_ns = clock.WallNs();
    cmd.twist[control::kVx] = 0.6;
    cmd.enable = true;
    cycle.controller().OnCommand(cmd);
    clock.AdvanceS(kDt);
    return cycle.Compute(kDt, true, "").control;
  };
  for (int i = 0; i < 200; ++i) tick(2.0);
  EXPECT_EQ(tick(2.0).mode, control::Mode::kDriving);
  EXPECT_NEAR(tick(2.0).limited[control::kVx], 0.6, 1e-9);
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
  EXPECT_LE(tick(7.0).limited[control::kVx], 0.3 * 1.0 + 1e-9);  // vx max 1.0 x 0.3
  // Below the exit threshold: after the hold it drives at full limits again.
  for (int i = 0; i < 100; ++i) count(tick(4.0));
  EXPECT_FALSE(cycle.uncertain());
  EXPECT_EQ(last, control::Mode::kDriving);
  EXPECT_EQ(transitions, 2);
}

// The cache warm-up before a deadline (VehicleCycle::Rehearse) must change nothing: two
// identical vehicles on identical plants (same seed, course with a step, so the
// estimator's contact observer and the model's ground-following turn are exercised),
// one rehearsing before every cycle, give bit-identical wheel commands and estimates.
TEST(CycleRehearse, ChangesNoOutputBitForBit) {
  VehicleConfig config;
  ManualClock clock_a, clock_b;
  sim::SimOptions sim;
  sim.geometry = config.geometry;
  sim.course = *sim::BuiltinCourse("step40").course;
  sim.seed = 5;
  SimPlant plant_a(sim, 100.0, 200.0), plant_b(sim, 100.0, 200.0);
  VehicleCycle a(config, clock_a, MakeEstimatorSource(config));
  VehicleCycle b(config, clock_b, MakeEstimatorSource(config));
  std::vector<sim::SensorFrame> frames;
  auto tick = [&](VehicleCycle& c, SimPlant& p, ManualClock& clk, bool rehearse, uint64_t seq) {
    control::BodyTwistCommand cmd;
    cmd.vehicle_id = config.vehicle_id;
    cmd.operator_id = "test";
    cmd.seq = seq;
    cmd.stamp_ns = clk.WallNs();
    cmd.twist[control::kVx] = 0.3;
    cmd.enable = true;
    c.controller().OnCommand(cmd);
    if (rehearse) c.Rehearse();
    clk.AdvanceS(kDt);
    const auto& out = c.Compute(kDt, true, "");
    p.Apply(out.wheel_command_radps, out.wheels_enabled, kDt);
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
