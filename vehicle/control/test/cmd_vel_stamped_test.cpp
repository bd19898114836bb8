// rt/cmd_vel as a ROS 2 TwistStamped: the header stamp is checked against
// cmd_vel_timeout_s (too old) and max_stamp_future_s (too far ahead); a rejected
// sample is counted and makes the source command zero, so a stale stream never moves
// the vehicle, while a fresh one drives as an unstamped Twist does.
#include <gtest/gtest.h>

#include "rover/control/controller.hpp"

namespace rover::control {
namespace {

constexpr double kCycleS = 0.01;  // 100 Hz

CmdVel Stamped(double vx, int64_t stamp_ns) {
  CmdVel c;
  c.twist[model::kVx] = vx;
  c.stamped = true;
  c.stamp_ns = stamp_ns;
  return c;
}

TEST(CmdVelStamped, FreshStampsDriveStaleAndFutureStampsAreRejectedAndCounted) {
  ManualClock clock;
  Controller controller(ControllerConfig{}, clock);
  ControlOutput out;
  for (int i = 0; i < 100; ++i) {
    clock.AdvanceS(kCycleS);
    EXPECT_EQ(controller.OnCmdVel(Stamped(0.5, clock.WallNs())), Verdict::kAccepted);
    out = controller.Step(kCycleS, false);
  }
  EXPECT_EQ(out.mode, Mode::kDriving);
  EXPECT_GT(out.limited[model::kVx], 0.4);

  // Stamps 0.3 s old (cmd_vel_timeout 0.25 s) or 0.6 s ahead (max_stamp_future 0.5 s).
  for (int i = 0; i < 50; ++i) {
    clock.AdvanceS(kCycleS);
    const int64_t stamp = clock.WallNs() + (i % 2 == 0 ? -SToNs(0.3) : SToNs(0.6));
    EXPECT_EQ(controller.OnCmdVel(Stamped(0.5, stamp)), Verdict::kStale);
    out = controller.Step(kCycleS, false);
  }
  EXPECT_EQ(out.mode, Mode::kStopped);
  EXPECT_EQ(out.limited[model::kVx], 0.0);
  EXPECT_EQ(controller.counters().stale_cmd_vel, 50u);
  EXPECT_EQ(controller.counters().stale, 50u);
}

TEST(CmdVelStamped, AStaleStreamFromStartNeverMoves) {
  ManualClock clock;
  Controller controller(ControllerConfig{}, clock);
  for (int i = 0; i < 200; ++i) {
    clock.AdvanceS(kCycleS);
    (void)controller.OnCmdVel(Stamped(0.8, clock.WallNs() - SToNs(1.0)));
    const auto out = controller.Step(kCycleS, false);
    ASSERT_EQ(out.limited[model::kVx], 0.0) << i;
    ASSERT_NE(out.mode, Mode::kDriving) << i;
  }
}

TEST(CmdVelStamped, UnstampedTwistsAreUnchecked) {
  ManualClock clock;
  Controller controller(ControllerConfig{}, clock);
  CmdVel c;
  c.twist[model::kVx] = 0.5;
  c.stamp_ns = -SToNs(100.0);  // ignored without `stamped`
  EXPECT_EQ(controller.OnCmdVel(c), Verdict::kAccepted);
}

}  // namespace
}  // namespace rover::control
