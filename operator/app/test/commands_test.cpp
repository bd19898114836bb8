#include "rover/operator/commands.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "rover/common/clock.hpp"

namespace rover::op {
namespace {

constexpr int64_t kStartWallNs = 1'765'000'000'123'456'789;

input::Command Drive(double vx, double wz) {
  input::Command c;
  c.enable = true;
  c.twist[model::kVx] = vx;
  c.twist[model::kWz] = wz;
  return c;
}

TEST(CommandSequencer, SeqStartsAtWallMicrosecondsAndIncreasesByOne) {
  CommandSequencer seq(kStartWallNs);
  const auto a = seq.Next(Drive(0.3, 0.0), kStartWallNs + 1'000);
  const auto b = seq.Next(Drive(0.3, 0.0), kStartWallNs + 20'000'000);
  EXPECT_EQ(a.seq, 1'765'000'000'123'456u + 1u);
  EXPECT_EQ(b.seq, a.seq + 1);
  EXPECT_EQ(a.stamp_ns, kStartWallNs + 1'000);
  EXPECT_EQ(b.stamp_ns, kStartWallNs + 20'000'000);
  EXPECT_EQ(seq.sent(), 2u);
}

TEST(CommandSequencer, ARestartedOperatorIsNewerThanItsPreviousRun) {
  // First run: 50 Hz for 100 s sends 5000 commands; a restart 1 s later starts
  // 1e6 microseconds later, so its first seq is still newer.
  CommandSequencer first(kStartWallNs);
  uint64_t last = 0;
  for (int i = 0; i < 5000; ++i) last = first.Next(Drive(0.1, 0.0), kStartWallNs + i * 20'000'000LL).seq;
  CommandSequencer second(kStartWallNs + 101'000'000'000LL);
  EXPECT_GT(second.Next(Drive(0.1, 0.0), kStartWallNs + 101'000'000'000LL).seq, last);
}

TEST(CommandSequencer, DisabledCommandsCarryAZeroTwist) {
  CommandSequencer seq(kStartWallNs);
  input::Command c = Drive(0.5, 1.0);
  c.enable = false;
  const auto out = seq.Next(c, kStartWallNs);
  EXPECT_FALSE(out.enable);
  EXPECT_TRUE(out.twist.isExactlyZero());
}

TEST(CommandSequencer, EnabledTwistIsCopiedExactly) {
  CommandSequencer seq(kStartWallNs);
  const auto out = seq.Next(Drive(0.3, -0.2), kStartWallNs);
  EXPECT_TRUE(out.enable);
  EXPECT_EQ(out.twist[model::kVx], 0.3);
  EXPECT_EQ(out.twist[model::kWz], -0.2);
  EXPECT_EQ(out.twist[model::kVy], 0.0);
}

TEST(CommandSequencer, NonFiniteTwistBecomesAStopAndIsCounted) {
  CommandSequencer seq(kStartWallNs);
  const auto out = seq.Next(Drive(std::numeric_limits<double>::quiet_NaN(), 0.0), kStartWallNs);
  EXPECT_FALSE(out.enable);
  EXPECT_TRUE(out.twist.isExactlyZero());
  EXPECT_EQ(seq.nonfinite_dropped(), 1u);
  const auto inf = seq.Next(Drive(0.1, std::numeric_limits<double>::infinity()), kStartWallNs);
  EXPECT_FALSE(inf.enable);
  EXPECT_EQ(seq.nonfinite_dropped(), 2u);
}

TEST(CommandSequencer, StampNeverGoesBackwardsWhenTheWallClockSteps) {
  CommandSequencer seq(kStartWallNs);
  const auto a = seq.Next(Drive(0.1, 0.0), kStartWallNs + 5'000'000'000LL);
  const auto b = seq.Next(Drive(0.1, 0.0), kStartWallNs);  // clock stepped back 5 s
  EXPECT_EQ(b.stamp_ns, a.stamp_ns);
  EXPECT_GT(b.seq, a.seq);
}

TEST(EstopSequencer, EngageAndClearAreNewSamplesWithFreshStamps) {
  EstopSequencer e(kStartWallNs, 1.0);
  EXPECT_FALSE(e.current().has_value());
  const auto engage = e.Engage(kStartWallNs + 10, 100, "test");
  const auto clear = e.Clear(kStartWallNs + 2'000'000'000LL, 200, "test clear");
  EXPECT_TRUE(engage.engaged);
  EXPECT_FALSE(clear.engaged);
  EXPECT_EQ(engage.seq, InitialSeq(kStartWallNs) + 1);
  EXPECT_EQ(clear.seq, engage.seq + 1);
  EXPECT_EQ(clear.stamp_ns, kStartWallNs + 2'000'000'000LL);
  EXPECT_EQ(clear.reason, "test clear");
}

TEST(EstopSequencer, AClearIsStampedAfterTheEngageEvenWithinOneClockTick) {
  EstopSequencer e(kStartWallNs, 1.0);
  const auto engage = e.Engage(kStartWallNs, 0, "");
  const auto clear = e.Clear(kStartWallNs, 0, "");  // same wall reading
  EXPECT_GT(clear.stamp_ns, engage.stamp_ns);
}

TEST(EstopSequencer, HeartbeatsResendTheSameSampleOncePerPeriod) {
  ManualClock clock;
  EstopSequencer e(kStartWallNs, 1.0);
  EXPECT_FALSE(e.Heartbeat(clock.MonotonicNs()).has_value()) << "nothing sent yet";
  const auto engage = e.Engage(clock.WallNs(), clock.MonotonicNs(), "x");
  clock.AdvanceS(0.5);
  EXPECT_FALSE(e.Heartbeat(clock.MonotonicNs()).has_value()) << "not due yet";
  clock.AdvanceS(0.5);
  const auto hb = e.Heartbeat(clock.MonotonicNs());
  ASSERT_TRUE(hb.has_value());
  EXPECT_EQ(hb->seq, engage.seq);
  EXPECT_EQ(hb->stamp_ns, engage.stamp_ns);
  EXPECT_TRUE(hb->engaged);
  EXPECT_FALSE(e.Heartbeat(clock.MonotonicNs()).has_value()) << "once per period";
  // A late poll (3.5 periods) gives one heartbeat, not a burst.
  clock.AdvanceS(3.5);
  EXPECT_TRUE(e.Heartbeat(clock.MonotonicNs()).has_value());
  EXPECT_FALSE(e.Heartbeat(clock.MonotonicNs()).has_value());
}

TEST(PeriodicDeadline, AdvancesByWholePeriodsWithoutDrift) {
  PeriodicDeadline d(1'000, 20'000'000);
  EXPECT_EQ(d.deadline_ns(), 20'001'000);
  d.Advance(20'003'000);  // woke 2 us late: the next deadline is still on the grid
  EXPECT_EQ(d.deadline_ns(), 40'001'000);
  EXPECT_EQ(d.missed(), 0u);
}

TEST(PeriodicDeadline, AnOverrunIsCountedAndReanchored) {
  PeriodicDeadline d(0, 20'000'000);
  d.Advance(75'000'000);      // work finished 3.75 periods after start
  EXPECT_EQ(d.missed(), 2u);  // deadlines at 40 and 60 ms passed unserved
  EXPECT_EQ(d.deadline_ns(), 95'000'000);
}

}  // namespace
}  // namespace rover::op
