#include "rover/common/clock.hpp"

#include <gtest/gtest.h>
#include <time.h>

namespace rover {
namespace {

TEST(ManualClock, MovesOnlyWhenAdvanced) {
  ManualClock clock(5'000, 100);
  EXPECT_EQ(clock.MonotonicNs(), 5'000);
  EXPECT_EQ(clock.WallNs(), 5'100);
  clock.AdvanceS(0.5);
  EXPECT_EQ(clock.MonotonicNs(), 5'000 + 500'000'000);
  EXPECT_EQ(clock.WallNs() - clock.MonotonicNs(), 100);
}

TEST(SystemClock, MonotonicNeverGoesBackAndSleepUntilReachesDeadline) {
  const auto& clock = SystemClock::Instance();
  const int64_t t0 = clock.MonotonicNs();
  SleepUntilMonotonicNs(t0 + 2'000'000);
  EXPECT_GE(clock.MonotonicNs(), t0 + 2'000'000);
  // Wall time is after 2020-01-01 on any sane machine.
  EXPECT_GT(clock.WallNs(), int64_t{1'577'836'800} * 1'000'000'000);
}

int64_t ThreadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

TEST(SystemClock, SleepWithSpinReachesTheDeadlineAndWithoutSpinDoesNotBurnTheCpu) {
  const auto& clock = SystemClock::Instance();
  int64_t t0 = clock.MonotonicNs();
  SleepUntilMonotonicNs(t0 + 5'000'000, 1'000'000);  // sleep 4 ms, spin 1 ms
  EXPECT_GE(clock.MonotonicNs(), t0 + 5'000'000);
  // spin 0 is a plain sleep: 20 ms asleep cost (far) less than 5 ms of CPU.
  const int64_t cpu0 = ThreadCpuNs();
  t0 = clock.MonotonicNs();
  SleepUntilMonotonicNs(t0 + 20'000'000, 0);
  EXPECT_GE(clock.MonotonicNs(), t0 + 20'000'000);
  EXPECT_LT(ThreadCpuNs() - cpu0, 5'000'000);
}

}  // namespace
}  // namespace rover
