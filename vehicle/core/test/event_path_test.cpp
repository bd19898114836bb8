// The event-driven command path (VehicleCycle::ApplyNow) between fixed-rate cycles:
// a 1 kHz command burst is rate-limited over the real time between applications, so
// no acceleration limit is exceeded whichever path applied a setpoint; the fail-safe
// gates hold on the event path too.
#include <gtest/gtest.h>

#include <random>

#include "rover/vehicle/cycle.hpp"
#include "sim_vehicle_fixture.hpp"

namespace rover::vehicle {
namespace {

class EventPathTest : public SimVehicleTest {
 protected:
  void SetUp() override { Make(/*truth=*/true, "flat", /*seed=*/5); }
  control::BodyTwistCommand Cmd(double vx, double wz) {
    return TestCommand(config_, clock_, ++seq_, vx, wz, "burst");
  }
  // Largest per-axis change the limits allow from `cur` toward `tgt` in dt.
  static double Allowed(const control::AxisLimit& lim, double cur, double tgt, double dt) {
    const bool speeding_up = cur * tgt >= 0.0 && std::abs(tgt) > std::abs(cur);
    return (speeding_up ? lim.max_accel : lim.max_decel) * dt + 1e-12;
  }
};

TEST_F(EventPathTest, OneKilohertzBurstNeverExceedsAnAccelerationLimit) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> vx(-1.0, 1.0), wz(-1.0, 1.0);
  const auto& limits = config_.control.limits.axes;
  model::Twist previous = model::Twist::Zero();
  model::Twist target = model::Twist::Zero();
  int64_t previous_ns = clock_.MonotonicNs();
  int events = 0, cycles = 0, moved = 0;
  const auto check = [&](const model::Twist& limited) {
    const double dt = NsToS(clock_.MonotonicNs() - previous_ns);
    for (model::TwistAxis axis : {model::kVx, model::kWz}) {
      const double delta = std::abs(limited[axis] - previous[axis]);
      ASSERT_LE(delta, Allowed(limits[static_cast<std::size_t>(axis)], previous[axis], target[axis], dt))
          << "axis " << model::kTwistAxisNames[static_cast<std::size_t>(axis)] << " after " << events
          << " events, " << cycles << " cycles (dt " << dt << " s)";
      if (delta > 0.0) ++moved;
    }
    previous = limited;
    previous_ns = clock_.MonotonicNs();
  };
  // 3 s: a command every 1 ms (a new random target every 50 ms, so the ramps matter),
  // a fixed-rate cycle every 10 ms in between, as the vehicle interleaves them.
  double cmd_vx = 0.0, cmd_wz = 0.0;
  int64_t advance_ns = 1000000;
  for (int ms = 1; ms <= 3000; ++ms) {
    clock_.AdvanceNs(advance_ns);
    advance_ns = 1000000;
    if (ms % 50 == 1) {
      cmd_vx = vx(rng);
      cmd_wz = wz(rng);
    }
    ASSERT_NE(cycle_->controller().OnCommand(Cmd(cmd_vx, cmd_wz)), control::Verdict::kStale);
    target[model::kVx] = cmd_vx;
    target[model::kWz] = cmd_wz;
    const auto& a = cycle_->ApplyNow();
    ++events;
    check(a.control.limited);
    // Before the loop's first cycle the plant's health is unknown: no motion (fail safe).
    EXPECT_EQ(a.wheels_enabled, cycles > 0);
    if (ms % 10 == 5) {  // the loop's cycle, half-way between two events
      clock_.AdvanceNs(500000);
      const auto& out = cycle_->Compute(kDt, hw::Health::Ok());
      ++cycles;
      check(out.control.limited);
      EXPECT_TRUE(plant_->Apply(out.wheel_command_radps, out.wheels_enabled, kDt).ok());
      Observe();
      advance_ns = 500000;  // back on the 1 ms event grid
    }
  }
  EXPECT_EQ(events, 3000);
  EXPECT_EQ(cycles, 300);
  EXPECT_GT(moved, 3000);  // the ramps did move on most applications
}

TEST_F(EventPathTest, SteadyBurstReachesTheTargetAtTheAccelerationLimit) {
  // 0 -> 0.8 m/s at 0.8 m/s^2 takes 1 s whether it is applied by 1 kHz events, by the
  // 100 Hz loop, or both: the limits integrate over time, not over applications.
  (void)cycle_->Compute(kDt, hw::Health::Ok());  // t = 0: the first application
  for (int ms = 1; ms <= 500; ++ms) {
    clock_.AdvanceNs(1000000);
    (void)cycle_->controller().OnCommand(Cmd(0.8, 0.0));
    (void)cycle_->ApplyNow();
    if (ms % 10 == 0) (void)cycle_->Compute(kDt, hw::Health::Ok());
  }
  EXPECT_NEAR(cycle_->ApplyNow().control.limited[model::kVx], 0.4, 1e-9);
}

TEST_F(EventPathTest, FailSafeGatesHoldOnTheEventPath) {
  (void)cycle_->Compute(kDt, hw::Health::Ok());
  clock_.AdvanceS(kDt);
  (void)cycle_->controller().OnCommand(Cmd(0.5, 0.0));
  clock_.AdvanceS(kDt);
  EXPECT_TRUE(cycle_->ApplyNow().wheels_enabled);
  // E-stop: zero at once on the next application.
  ASSERT_TRUE(cycle_->controller().OnEmergencyStop(TestEstop(config_, clock_, 1, /*engaged=*/true)));
  clock_.AdvanceS(0.001);
  const auto& stopped = cycle_->ApplyNow();
  EXPECT_FALSE(stopped.wheels_enabled);
  EXPECT_TRUE(stopped.wheel_command_radps.isZero());
  // An unhealthy plant (as the loop last saw it) never gets motion from an event either.
  EventPathTest::TearDown();
  SetUp();
  (void)cycle_->Compute(kDt, hw::Health::Fault("plant: test"));
  (void)cycle_->controller().OnCommand(Cmd(0.5, 0.0));
  clock_.AdvanceS(kDt);
  EXPECT_FALSE(cycle_->ApplyNow().wheels_enabled);
}

}  // namespace
}  // namespace rover::vehicle
