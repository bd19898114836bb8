#include "rover/operator/link_health.hpp"

#include <gtest/gtest.h>

#include "rover/common/clock.hpp"

namespace rover::op {
namespace {

constexpr int64_t kMs = 1'000'000;

// Feeds a 50 Hz state stream for `seconds`; every state is stamped 3 ms
// before it is received (the latency).
void Stream(ManualClock& clock, LinkMonitor& link, double seconds) {
  const int n = static_cast<int>(seconds * 50.0);
  for (int i = 0; i < n; ++i) {
    clock.AdvanceNs(20 * kMs);
    link.OnState(clock.MonotonicNs(), clock.WallNs(), clock.WallNs() - 3 * kMs, 0.012);
    EXPECT_EQ(link.Update(clock.MonotonicNs()), LinkEvent::kNone);
  }
}

TEST(RateMeter, CountsEventsInTheWindowAndFallsToZero) {
  RateMeter rate(1.0);
  for (int i = 1; i <= 100; ++i) rate.Add(i * 20 * kMs);  // 50 Hz for 2 s
  EXPECT_DOUBLE_EQ(rate.RateHz(2000 * kMs), 50.0);
  EXPECT_DOUBLE_EQ(rate.RateHz(2500 * kMs), 25.0);  // half the window is silent
  EXPECT_DOUBLE_EQ(rate.RateHz(3001 * kMs), 0.0);
  EXPECT_EQ(rate.total(), 100u);
}

TEST(LinkMonitor, BeforeTheFirstStateTheLinkIsWaitingNotLost) {
  ManualClock clock;
  LinkMonitor link(0.5, 1.0);
  clock.AdvanceS(10.0);
  EXPECT_EQ(link.Update(clock.MonotonicNs()), LinkEvent::kNone);
  const auto s = link.Snapshot(clock.MonotonicNs());
  EXPECT_FALSE(s.ever_received);
  EXPECT_FALSE(s.lost);
  EXPECT_EQ(s.state_age_s, -1.0);
}

TEST(LinkMonitor, SteadyStreamGivesRateLatencyAndCommandAge) {
  ManualClock clock;
  LinkMonitor link(0.5, 1.0);
  Stream(clock, link, 2.0);
  const auto s = link.Snapshot(clock.MonotonicNs());
  EXPECT_TRUE(s.ever_received);
  EXPECT_FALSE(s.lost);
  EXPECT_DOUBLE_EQ(s.state_rate_hz, 50.0);
  EXPECT_NEAR(s.latency_s, 0.003, 1e-12);
  EXPECT_DOUBLE_EQ(s.command_age_s, 0.012);
  EXPECT_DOUBLE_EQ(s.state_age_s, 0.0);
  EXPECT_EQ(s.states_received, 100u);
}

TEST(LinkMonitor, LostExactlyOnceAfterTheTimeoutThenRestored) {
  ManualClock clock;
  LinkMonitor link(0.5, 1.0);
  Stream(clock, link, 1.0);
  clock.AdvanceS(0.5);  // exactly the timeout: not yet lost (the rule is "> timeout")
  EXPECT_EQ(link.Update(clock.MonotonicNs()), LinkEvent::kNone);
  clock.AdvanceNs(1 * kMs);
  EXPECT_EQ(link.Update(clock.MonotonicNs()), LinkEvent::kLost);
  EXPECT_TRUE(link.lost());
  clock.AdvanceS(2.0);
  EXPECT_EQ(link.Update(clock.MonotonicNs()), LinkEvent::kNone) << "lost is reported once";
  const auto lost = link.Snapshot(clock.MonotonicNs());
  EXPECT_TRUE(lost.lost);
  EXPECT_DOUBLE_EQ(lost.state_rate_hz, 0.0);
  EXPECT_NEAR(lost.state_age_s, 2.501, 1e-9);
  EXPECT_EQ(lost.lost_events, 1u);

  clock.AdvanceNs(20 * kMs);
  EXPECT_EQ(link.OnState(clock.MonotonicNs(), clock.WallNs(), clock.WallNs() - kMs, 0.0),
            LinkEvent::kRestored);
  EXPECT_FALSE(link.lost());
  EXPECT_EQ(link.OnState(clock.MonotonicNs(), clock.WallNs(), clock.WallNs() - kMs, 0.0), LinkEvent::kNone);
}

TEST(LinkMonitor, LatencyIncludesClockOffsetAndCanBeNegative) {
  // The vehicle's clock 10 ms ahead of ours: receive - stamp < 0. Reported as
  // is, so a bad clock sync is visible on the dashboard.
  ManualClock clock;
  LinkMonitor link(0.5, 1.0);
  link.OnState(clock.MonotonicNs(), clock.WallNs(), clock.WallNs() + 10 * kMs, 0.0);
  EXPECT_NEAR(link.Snapshot(clock.MonotonicNs()).latency_s, -0.010, 1e-12);
}

}  // namespace
}  // namespace rover::op
