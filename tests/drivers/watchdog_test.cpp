// The reference driver's setpoint watchdog (drivers/reference/src/wheel_watchdog.hpp):
// it follows a fresh enabled setpoint and brakes to zero without one.
#include <gtest/gtest.h>

#include <limits>

#include "wheel_watchdog.hpp"

namespace rover::driver {
namespace {

constexpr int64_t kTimeoutNs = 200'000'000;  // 0.2 s, the driver's default

hw::WheelSetpoint Enabled(double rate_radps) {
  hw::WheelSetpoint s;
  s.enable = true;
  s.wheel_rate_radps.fill(rate_radps);
  return s;
}

TEST(WheelWatchdog, BrakesBeforeTheFirstSetpoint) {
  WheelWatchdog watchdog(kTimeoutNs);
  EXPECT_EQ(watchdog.RatesAt(1'000), WheelRates{});
  EXPECT_EQ(watchdog.timeouts(), 0u);
}

TEST(WheelWatchdog, FollowsAFreshSetpointUpToTheTimeout) {
  WheelWatchdog watchdog(kTimeoutNs);
  ASSERT_TRUE(watchdog.Accept(Enabled(2.0), 1'000'000'000));
  EXPECT_EQ(watchdog.RatesAt(1'000'000'000)[0], 2.0);
  EXPECT_EQ(watchdog.RatesAt(1'000'000'000 + kTimeoutNs)[5], 2.0);
  EXPECT_EQ(watchdog.timeouts(), 0u);
}

TEST(WheelWatchdog, BrakesToZeroWhenSetpointsStopAndCountsItOnce) {
  WheelWatchdog watchdog(kTimeoutNs);
  ASSERT_TRUE(watchdog.Accept(Enabled(2.0), 1'000'000'000));
  EXPECT_EQ(watchdog.RatesAt(1'100'000'000)[0], 2.0);
  EXPECT_EQ(watchdog.RatesAt(1'000'000'001 + kTimeoutNs), WheelRates{});
  EXPECT_EQ(watchdog.RatesAt(2'000'000'000), WheelRates{});
  EXPECT_EQ(watchdog.timeouts(), 1u);
  // A new setpoint is followed again.
  ASSERT_TRUE(watchdog.Accept(Enabled(-1.0), 3'000'000'000));
  EXPECT_EQ(watchdog.RatesAt(3'000'000'000)[3], -1.0);
}

TEST(WheelWatchdog, EnableFalseBrakesWhateverTheRatesSay) {
  WheelWatchdog watchdog(kTimeoutNs);
  hw::WheelSetpoint s = Enabled(3.0);
  s.enable = false;
  ASSERT_TRUE(watchdog.Accept(s, 1'000'000'000));
  EXPECT_EQ(watchdog.RatesAt(1'000'000'000), WheelRates{});
  EXPECT_EQ(watchdog.timeouts(), 0u);  // asked for, not a timeout
}

TEST(WheelWatchdog, RejectsANonFiniteRateAndKeepsTimingTheLastGoodOne) {
  WheelWatchdog watchdog(kTimeoutNs);
  ASSERT_TRUE(watchdog.Accept(Enabled(1.0), 1'000'000'000));
  hw::WheelSetpoint bad = Enabled(1.0);
  bad.wheel_rate_radps[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(watchdog.Accept(bad, 1'100'000'000));
  EXPECT_EQ(watchdog.RatesAt(1'150'000'000)[2], 1.0);
  // The rejected setpoint did not refresh it: the timeout runs from the good one.
  EXPECT_EQ(watchdog.RatesAt(1'250'000'000), WheelRates{});
}

}  // namespace
}  // namespace rover::driver
