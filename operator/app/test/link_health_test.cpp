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
    link.OnState(clock.MonotonicNs(), clock.WallNs(),
                 StateLinkStamps{clock.WallNs() - 3 * kMs, static_cast<uint64_t>(i + 1), 0.012, 0});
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
  EXPECT_EQ(
      link.OnState(clock.MonotonicNs(), clock.WallNs(), StateLinkStamps{clock.WallNs() - kMs, 200, 0.0, 0}),
      LinkEvent::kRestored);
  EXPECT_FALSE(link.lost());
  EXPECT_EQ(
      link.OnState(clock.MonotonicNs(), clock.WallNs(), StateLinkStamps{clock.WallNs() - kMs, 201, 0.0, 0}),
      LinkEvent::kNone);
}

TEST(LinkMonitor, BeforeARoundTripTheLatencyIncludesTheClockOffset) {
  // The vehicle's clock 10 ms ahead of ours and no command sent yet: receive - stamp
  // < 0, reported as is (clock_synced false says the offset is in it).
  ManualClock clock;
  LinkMonitor link(0.5, 1.0);
  link.OnState(clock.MonotonicNs(), clock.WallNs(), StateLinkStamps{clock.WallNs() + 10 * kMs, 1, -1.0, 0});
  const auto s = link.Snapshot(clock.MonotonicNs());
  EXPECT_FALSE(s.clock_synced);
  EXPECT_NEAR(s.latency_s, -0.010, 1e-12);
}

// A link with `up_ms` / `down_ms` one-way delays and a vehicle clock `offset_ms` ahead:
// commands at 50 Hz, the vehicle accepts each on arrival and states name the newest.
struct EmulatedLink {
  ManualClock clock;  // ours; the vehicle's is clock + offset
  LinkMonitor link{0.5, 1.0};
  int64_t offset_ns = 0;
  uint64_t seq = 1000;

  // One command, then the state the vehicle sends `hold_ms` after accepting it.
  void Exchange(int64_t up_ns, int64_t down_ns, int64_t hold_ns, uint64_t state_seq) {
    clock.AdvanceNs(20 * kMs);
    const int64_t t1 = clock.WallNs();
    link.OnCommandSent(++seq, t1);
    const int64_t t2 = t1 + up_ns + offset_ns;
    const int64_t t3 = t2 + hold_ns;
    clock.AdvanceNs(up_ns + hold_ns + down_ns);
    link.OnState(clock.MonotonicNs(), clock.WallNs(),
                 StateLinkStamps{t3, state_seq, static_cast<double>(hold_ns) * 1e-9, seq});
    clock.AdvanceNs(-(up_ns + hold_ns + down_ns));  // commands overlap the round trips
  }
};

TEST(LinkMonitor, RoundTripsGiveTheOffsetTheOneWayLatencyAndTheRtt) {
  EmulatedLink e;
  e.offset_ns = 3'700 * kMs;  // the vehicle's clock 3.7 s ahead
  // 150 ms each way, +-30 ms of jitter drawn per direction; one exchange is symmetric
  // (the quickest), as a window of a few hundred makes likely.
  const int64_t jitter_ms[] = {12, -30, 25, 4, -17, 30, -8};
  for (int i = 0; i < 200; ++i) {
    const int64_t up = (150 + jitter_ms[i % 7]) * kMs;
    const int64_t down = (150 + jitter_ms[(i + 3) % 7]) * kMs;
    e.Exchange(i == 100 ? 120 * kMs : up, i == 100 ? 120 * kMs : down, 7 * kMs, static_cast<uint64_t>(i + 1));
  }
  e.clock.AdvanceNs(400 * kMs);  // past the last state's arrival
  const auto s = e.link.Snapshot(e.clock.MonotonicNs(), e.clock.WallNs());
  ASSERT_TRUE(s.clock_synced);
  EXPECT_NEAR(s.clock_offset_s, 3.7, 1e-9);  // from the symmetric, quickest exchange
  EXPECT_NEAR(s.rtt_min_s, 0.240, 1e-9);
  EXPECT_NEAR(s.rtt_s, 0.300, 0.035);
  EXPECT_NEAR(s.latency_s, 0.150, 0.031);  // the last state's own down delay
  EXPECT_NEAR(s.latency_median_s, 0.150, 0.010);
  EXPECT_NE(FormatLinkSummary(s).find("one-way 1"), std::string::npos) << FormatLinkSummary(s);
  EXPECT_GT(s.newest_state_age_s, s.latency_s - 1e-9);
}

TEST(LinkMonitor, LossComesFromSeqGapsAtTheStreamsOwnStride) {
  // The decimated stream: every 5th state, one in ten of those lost.
  ManualClock clock;
  LinkMonitor link(0.5, 1.0, 10.0);
  for (uint64_t n = 1; n <= 100; ++n) {
    clock.AdvanceNs(100 * kMs);
    if (n % 10 == 3) continue;
    link.OnState(clock.MonotonicNs(), clock.WallNs(), StateLinkStamps{clock.WallNs(), 5 * n, -1.0, 0});
  }
  const auto s = link.Snapshot(clock.MonotonicNs());
  EXPECT_EQ(s.state_stride, 5u);
  EXPECT_NEAR(s.state_loss, 0.10, 0.011);
}

TEST(LinkMonitor, AVehicleRestartStartsTheLossCountOver) {
  ManualClock clock;
  LinkMonitor link(0.5, 1.0, 10.0);
  for (uint64_t n : {100, 101, 105, 1, 2, 3}) {
    clock.AdvanceNs(20 * kMs);
    link.OnState(clock.MonotonicNs(), clock.WallNs(), StateLinkStamps{clock.WallNs(), n, -1.0, 0});
  }
  EXPECT_DOUBLE_EQ(link.Snapshot(clock.MonotonicNs()).state_loss, 0.0);
}

}  // namespace
}  // namespace rover::op
