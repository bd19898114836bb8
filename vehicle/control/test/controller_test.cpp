// The controller with an injected clock: every validation rule, the watchdog,
// the e-stop latch and the "fresh enabled command" rule, cycle by cycle.
#include "rover/control/controller.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace rover::control {
namespace {

constexpr double kDt = 0.01;  // 100 Hz

class ControllerTest : public ::testing::Test {
 protected:
  ControllerTest() : controller_(ControllerConfig{}, clock_) {}

  BodyTwistCommand Cmd(double vx, bool enable = true) {
    BodyTwistCommand c;
    c.vehicle_id = "rover1";
    c.operator_id = "op";
    c.seq = ++seq_;
    c.stamp_ns = clock_.WallNs();
    c.twist[model::kVx] = vx;
    c.enable = enable;
    return c;
  }
  EmergencyStop Estop(bool engaged) {
    EmergencyStop e;
    e.vehicle_id = "rover1";
    e.operator_id = "op";
    e.seq = ++estop_seq_;
    e.stamp_ns = clock_.WallNs();
    e.engaged = engaged;
    return e;
  }
  // Runs n cycles, feeding a fresh command each cycle when `feed` is set.
  ControlOutput Run(int n, double vx = 0.0, bool feed = false) {
    ControlOutput out;
    for (int i = 0; i < n; ++i) {
      if (feed) controller_.OnCommand(Cmd(vx));
      clock_.AdvanceS(kDt);
      out = controller_.Step(kDt, false);
    }
    return out;
  }

  ManualClock clock_;
  Controller controller_;
  uint64_t seq_ = 0;
  uint64_t estop_seq_ = 0;
};

TEST_F(ControllerTest, StartsStoppedAndDrivesOnAValidCommandWithinAccelLimits) {
  EXPECT_EQ(controller_.Step(kDt, false).mode, Mode::kStarting);
  const auto out = Run(10, 0.5, true);
  EXPECT_EQ(out.mode, Mode::kDriving);
  EXPECT_EQ(out.source, Source::kRoverCmd);
  // 10 cycles at 0.8 m/s^2: 0.08 m/s, not the commanded 0.5.
  EXPECT_NEAR(out.limited[model::kVx], 0.08, 1e-9);
  EXPECT_NEAR(Run(100, 0.5, true).limited[model::kVx], 0.5, 1e-9);
}

// Speed assistance: forward speed capped (the rate limits brake to it), the mode
// degraded with the reason; a command that overrides it and backward motion pass.
TEST_F(ControllerTest, TheAssistSpeedLimitCapsForwardSpeedUnlessTheCommandOverridesIt) {
  Run(200, 0.5, true);  // 0.5 m/s reached
  controller_.SetAssistSpeedLimit(0.1, "speed assistance: test");
  ControlOutput out = Run(100, 0.5, true);
  EXPECT_NEAR(out.limited[model::kVx], 0.1, 1e-9);
  EXPECT_EQ(out.mode, Mode::kDegraded);
  EXPECT_STREQ(out.detail, "speed assistance: test");
  for (int i = 0; i < 100; ++i) {
    BodyTwistCommand c = Cmd(0.5);
    c.assist_override = true;
    controller_.OnCommand(c);
    clock_.AdvanceS(kDt);
    out = controller_.Step(kDt, false);
  }
  EXPECT_NEAR(out.limited[model::kVx], 0.5, 1e-9);
  EXPECT_EQ(out.mode, Mode::kDriving);
  controller_.SetAssistSpeedLimit(0.0, "speed assistance: stop");
  EXPECT_NEAR(Run(200, -0.3, true).limited[model::kVx], -0.3, 1e-9);  // backing away is never limited
  EXPECT_NEAR(Run(200, 0.3, true).limited[model::kVx], 0.0, 1e-9);
  controller_.SetAssistSpeedLimit(std::numeric_limits<double>::infinity(), "");
  EXPECT_NEAR(Run(200, 0.3, true).limited[model::kVx], 0.3, 1e-9);
}

TEST_F(ControllerTest, NonFiniteCommandsAreRejectedCountedAndStopTheSource) {
  Run(100, 0.5, true);
  auto bad = Cmd(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(controller_.OnCommand(bad), Verdict::kNonFinite);
  auto inf = Cmd(0.1);
  inf.twist[model::kWz] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(controller_.OnCommand(inf), Verdict::kNonFinite);
  EXPECT_EQ(controller_.counters().nonfinite, 2u);
  const auto out = Run(10);  // within cmd_timeout: the rejection, not the watchdog, stops it
  EXPECT_EQ(out.mode, Mode::kStopped);
  EXPECT_STREQ(out.detail, "rejected a non-finite (NaN/Inf) command");
  EXPECT_EQ(out.limited[model::kVx], 0.0);  // ramped to zero at the stop deceleration
}

TEST_F(ControllerTest, OutOfRangeIsClampedAndReported) {
  auto c = Cmd(5.0);          // limit 1.0 m/s
  c.twist[model::kVy] = 0.3;  // lateral velocity is not controllable: limit 0
  EXPECT_EQ(controller_.OnCommand(c), Verdict::kClamped);
  EXPECT_EQ(controller_.counters().clamped, 1u);
  const auto out = Run(300, 5.0, true);
  EXPECT_NEAR(out.limited[model::kVx], 1.0, 1e-12);
  EXPECT_EQ(out.limited[model::kVy], 0.0);
  EXPECT_EQ(out.commanded[model::kVx], 5.0);  // the request is reported as it came
}

TEST_F(ControllerTest, StaleByStampIsRejectedAndStops) {
  Run(50, 0.5, true);
  auto old = Cmd(0.5);
  old.stamp_ns -= SToNs(0.6);  // older than max_stamp_age (0.5 s)
  EXPECT_EQ(controller_.OnCommand(old), Verdict::kStale);
  auto future = Cmd(0.5);
  future.stamp_ns += SToNs(0.6);
  EXPECT_EQ(controller_.OnCommand(future), Verdict::kStale);
  EXPECT_EQ(controller_.counters().stale, 2u);
  const auto out = Run(20);
  EXPECT_EQ(out.mode, Mode::kStopped);
  EXPECT_EQ(out.limited[model::kVx], 0.0);
}

TEST_F(ControllerTest, SeqNotNewerIsIgnoredPerOperator) {
  auto c = Cmd(0.5);
  EXPECT_EQ(controller_.OnCommand(c), Verdict::kAccepted);
  EXPECT_EQ(controller_.OnCommand(c), Verdict::kOldSeq);  // duplicate
  auto older = c;
  older.seq = c.seq - 1;
  EXPECT_EQ(controller_.OnCommand(older), Verdict::kOldSeq);
  auto other_operator = c;  // same seq from another operator is its own sequence
  other_operator.operator_id = "op2";
  EXPECT_EQ(controller_.OnCommand(other_operator), Verdict::kAccepted);
  EXPECT_EQ(controller_.counters().old_seq, 2u);
}

TEST_F(ControllerTest, OtherVehicleIdsAreIgnored) {
  auto c = Cmd(0.5);
  c.vehicle_id = "rover2";
  EXPECT_EQ(controller_.OnCommand(c), Verdict::kOtherVehicle);
  EXPECT_EQ(Run(20).mode, Mode::kStarting);
  EXPECT_EQ(controller_.counters().other_vehicle, 1u);
  auto e = Estop(true);
  e.vehicle_id = "rover2";
  EXPECT_FALSE(controller_.OnEmergencyStop(e));
  EXPECT_FALSE(controller_.Step(kDt, false).estop_latched);
}

TEST_F(ControllerTest, WatchdogStopsWithinTimeoutPlusRampAndLatches) {
  Run(100, 0.3, true);
  // The stream stops. Until cmd_timeout (0.25 s) the last command holds.
  ControlOutput out = Run(24);
  EXPECT_EQ(out.mode, Mode::kDriving);
  EXPECT_NEAR(out.limited[model::kVx], 0.3, 1e-9);
  // Past the timeout: the stop ramp (50 m/s^2) takes 0.3 m/s to zero in one cycle.
  out = Run(2);
  EXPECT_EQ(out.mode, Mode::kStoppedNoCommand);
  EXPECT_EQ(out.limited[model::kVx], 0.0);
  EXPECT_EQ(controller_.counters().watchdog_trips, 1u);
  // Still latched when the source resumes with an *old* command (replay).
  auto replay = Cmd(0.3);
  replay.stamp_ns -= SToNs(0.3);  // produced before the trip, not stale by age
  controller_.OnCommand(replay);
  out = Run(10);
  EXPECT_EQ(out.mode, Mode::kStopped);
  EXPECT_EQ(out.limited[model::kVx], 0.0);
  // A fresh enabled command re-arms.
  out = Run(10, 0.3, true);
  EXPECT_EQ(out.mode, Mode::kDriving);
  EXPECT_GT(out.limited[model::kVx], 0.0);
}

TEST_F(ControllerTest, DisabledCommandsStopWithoutTheWatchdog) {
  Run(100, 0.3, true);
  controller_.OnCommand(Cmd(0.3, /*enable=*/false));
  const auto out = Run(5);
  EXPECT_EQ(out.mode, Mode::kStopped);
  EXPECT_EQ(out.limited[model::kVx], 0.0);
  EXPECT_EQ(controller_.counters().watchdog_trips, 0u);
}

TEST_F(ControllerTest, EstopZeroesAtOnceLatchesAndNeedsExplicitClearThenFreshEnable) {
  Run(200, 0.5, true);
  EXPECT_TRUE(controller_.OnEmergencyStop(Estop(true)));
  ControlOutput out = Run(1, 0.5, true);
  EXPECT_EQ(out.mode, Mode::kEstop);
  EXPECT_TRUE(out.zero_now);
  EXPECT_EQ(out.limited[model::kVx], 0.0);
  // Commands keep arriving: still e-stopped.
  EXPECT_EQ(Run(100, 0.5, true).mode, Mode::kEstop);
  // A heartbeat (same sample again) and a replayed old clear do nothing.
  auto engage = Estop(true);
  controller_.OnEmergencyStop(engage);
  EXPECT_FALSE(controller_.OnEmergencyStop(engage));
  auto old_clear = Estop(false);
  old_clear.stamp_ns = engage.stamp_ns - 1;
  EXPECT_FALSE(controller_.OnEmergencyStop(old_clear));
  EXPECT_EQ(Run(5, 0.5, true).mode, Mode::kEstop);
  // Explicit clear: stopped, not driving, until a command produced after it.
  clock_.AdvanceS(0.01);
  EXPECT_TRUE(controller_.OnEmergencyStop(Estop(false)));
  auto before_clear = Cmd(0.5);
  before_clear.stamp_ns -= SToNs(0.05);
  controller_.OnCommand(before_clear);
  out = Run(1);
  EXPECT_EQ(out.mode, Mode::kStopped);
  EXPECT_FALSE(out.estop_latched);
  EXPECT_EQ(out.limited[model::kVx], 0.0);
  // cmd_vel cannot re-arm after an e-stop.
  CmdVel cv;
  cv.twist[model::kVx] = 0.2;
  controller_.OnCmdVel(cv);
  EXPECT_EQ(Run(1).mode, Mode::kStopped);
  out = Run(5, 0.5, true);
  EXPECT_EQ(out.mode, Mode::kDriving);
  EXPECT_EQ(controller_.counters().estop_events, 1u);
}

TEST_F(ControllerTest, CmdVelDrivesWhenAloneAndRoverCmdWinsByPriority) {
  CmdVel cv;
  cv.twist[model::kWz] = 0.4;
  ControlOutput out;
  for (int i = 0; i < 100; ++i) {
    controller_.OnCmdVel(cv);
    clock_.AdvanceS(kDt);
    out = controller_.Step(kDt, false);
  }
  EXPECT_EQ(out.source, Source::kCmdVel);
  EXPECT_NEAR(out.limited[model::kWz], 0.4, 1e-9);
  for (int i = 0; i < 100; ++i) {
    controller_.OnCmdVel(cv);
    controller_.OnCommand(Cmd(0.2));
    clock_.AdvanceS(kDt);
    out = controller_.Step(kDt, false);
  }
  EXPECT_EQ(out.source, Source::kRoverCmd);
  EXPECT_NEAR(out.limited[model::kWz], 0.0, 1e-9);
  EXPECT_NEAR(out.limited[model::kVx], 0.2, 1e-9);
  // rover/cmd goes quiet while cmd_vel continues: cmd_vel takes over, no trip.
  for (int i = 0; i < 50; ++i) {
    controller_.OnCmdVel(cv);
    clock_.AdvanceS(kDt);
    out = controller_.Step(kDt, false);
  }
  EXPECT_EQ(out.source, Source::kCmdVel);
  EXPECT_EQ(controller_.counters().watchdog_trips, 0u);
}

TEST_F(ControllerTest, SingularConfigurationDegradesLimits) {
  ControlOutput out;
  for (int i = 0; i < 300; ++i) {
    controller_.OnCommand(Cmd(1.0));
    clock_.AdvanceS(kDt);
    out = controller_.Step(kDt, /*singular=*/true);
  }
  EXPECT_EQ(out.mode, Mode::kDegraded);
  EXPECT_NEAR(out.limited[model::kVx], 0.3, 1e-9);  // 1.0 m/s limit scaled by 0.3
}

TEST_F(ControllerTest, DegradedModeHoldsUntilTheConfigurationStaysRegular) {
  // The singular flag flickers (one cycle on, a few off): the mode stays DEGRADED and
  // leaves it only degraded_hold_s (0.3 s) after the last singular cycle.
  ControlOutput out;
  int mode_changes = 0;
  Mode last = Mode::kStarting;
  for (int i = 0; i < 100; ++i) {
    controller_.OnCommand(Cmd(0.2));
    clock_.AdvanceS(kDt);
    out = controller_.Step(kDt, /*singular=*/i % 5 == 0);
    if (i > 0 && out.mode != last) ++mode_changes;
    last = out.mode;
    EXPECT_EQ(out.mode, Mode::kDegraded) << "cycle " << i;
  }
  EXPECT_EQ(mode_changes, 0);
  int regular_cycles = 0;
  while (out.mode == Mode::kDegraded && regular_cycles < 1000) {
    controller_.OnCommand(Cmd(0.2));
    clock_.AdvanceS(kDt);
    out = controller_.Step(kDt, false);
    ++regular_cycles;
  }
  EXPECT_EQ(out.mode, Mode::kDriving);
  // The last singular cycle was 4 cycles before the loop ended; 0.3 s in all.
  EXPECT_NEAR((regular_cycles + 4) * kDt, 0.3, kDt + 1e-9);
}

TEST_F(ControllerTest, CommandAgeIsReported) {
  EXPECT_EQ(controller_.Step(kDt, false).command_age_s, -1.0);
  controller_.OnCommand(Cmd(0.1));
  clock_.AdvanceS(0.1);
  EXPECT_NEAR(controller_.Step(kDt, false).command_age_s, 0.1, 1e-9);
}

}  // namespace
}  // namespace rover::control
