// The emulated link's per-packet decisions, on seeded runs: the loss share within
// binomial bounds, the delay within delay ± jitter and centred on the delay, the order of
// arrival kept, the same seed giving the same fates, and a cut dropping everything.
#include "release_scheduler.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rover::link {
namespace {

using namespace std::chrono_literals;
using std::chrono::nanoseconds;

constexpr std::uint64_t kSeed = 7;

// n arrivals `spacing` apart from t = 0, every due packet taken as it comes due.
struct Fed {
  std::vector<Fate> fates;
  std::vector<InFlight> released;
};
Fed Feed(ReleaseScheduler& s, int n, nanoseconds spacing) {
  Fed run;
  for (int i = 0; i < n; ++i) {
    const TimePoint t = TimePoint{} + spacing * i;
    s.TakeDue(t, &run.released);
    run.fates.push_back(s.Admit(static_cast<std::uint32_t>(i), t));
  }
  s.TakeDue(TimePoint::max(), &run.released);
  return run;
}

TEST(ReleaseScheduler, TheLossShareOf100kPacketsIsWithinBinomialBounds) {
  ReleaseScheduler s(150ms, 30ms, 0.05, kSeed);
  const int n = 100000;
  const Fed run = Feed(s, n, 1ms);
  // Binomial(n, 0.05): mean 5000, standard deviation sqrt(n p (1 - p)) = 68.9; five
  // deviations either way (a fixed seed: the bound is for a change of generator).
  EXPECT_NEAR(static_cast<double>(s.counters().lost), 5000.0, 5 * 68.9);
  EXPECT_EQ(s.counters().lost + s.counters().passed, static_cast<std::uint64_t>(n));
  EXPECT_EQ(run.released.size(), s.counters().passed);
  EXPECT_EQ(s.counters().cut, 0u);
}

TEST(ReleaseScheduler, NoLossAndCertainLossAreExact) {
  ReleaseScheduler none(10ms, 0ms, 0.0, kSeed);
  (void)Feed(none, 1000, 1ms);
  EXPECT_EQ(none.counters().lost, 0u);
  ReleaseScheduler all(10ms, 0ms, 1.0, kSeed);
  (void)Feed(all, 1000, 1ms);
  EXPECT_EQ(all.counters().passed, 0u);
  EXPECT_EQ(all.counters().lost, 1000u);
}

TEST(ReleaseScheduler, DenseTrafficKeepsItsOrderAndStaysWithinDelayPlusMinusJitter) {
  // 0.1 ms apart, far closer than the jitter's 60 ms span: without the max() half the
  // packets would overtake one another.
  ReleaseScheduler s(150ms, 30ms, 0.05, kSeed);
  const Fed run = Feed(s, 20000, 100us);
  ASSERT_GT(run.released.size(), 18000u);
  for (std::size_t i = 0; i < run.released.size(); ++i) {
    const InFlight& p = run.released[i];
    const auto delay = p.release - p.arrival;
    ASSERT_GE(delay, 120ms) << i;
    ASSERT_LE(delay, 180ms) << i;
    if (i > 0) {
      ASSERT_GT(p.id, run.released[i - 1].id) << "released in order of arrival";
      ASSERT_GE(p.release, run.released[i - 1].release) << i;
    }
  }
}

TEST(ReleaseScheduler, SparseTrafficSeesAUniformDelayCentredOnTheDelay) {
  // 100 ms apart, more than the jitter's span: no packet waits for the one before, each
  // delay is 150 ms + U(-30, 30) ms: mean 150, standard deviation 60 / sqrt(12) = 17.3.
  ReleaseScheduler s(150ms, 30ms, 0.0, kSeed);
  const Fed run = Feed(s, 10000, 100ms);
  ASSERT_EQ(run.released.size(), 10000u);
  double min_ms = 1e9, max_ms = 0.0, sum = 0.0, sum2 = 0.0;
  for (const InFlight& p : run.released) {
    const double ms = std::chrono::duration<double, std::milli>(p.release - p.arrival).count();
    min_ms = std::min(min_ms, ms);
    max_ms = std::max(max_ms, ms);
    sum += ms;
    sum2 += ms * ms;
  }
  const double mean = sum / 10000.0;
  const double sd = std::sqrt(sum2 / 10000.0 - mean * mean);
  // The mean of 10^4 draws is within 5 standard errors (17.3 / 100) of 150.
  EXPECT_NEAR(mean, 150.0, 5 * 0.173);
  EXPECT_NEAR(sd, 17.32, 0.5);
  EXPECT_NEAR(s.counters().MeanDelayMs(), mean, 1e-6);
  EXPECT_GE(min_ms, 120.0);
  EXPECT_LT(min_ms, 121.0) << "10^4 uniform draws reach within 0.1 % of each end";
  EXPECT_LE(max_ms, 180.0);
  EXPECT_GT(max_ms, 179.0);
}

TEST(ReleaseScheduler, TheSameSeedGivesTheSameFatesAndAnotherSeedOthers) {
  ReleaseScheduler a(150ms, 30ms, 0.05, kSeed), b(150ms, 30ms, 0.05, kSeed), c(150ms, 30ms, 0.05, kSeed + 1);
  const Fed ra = Feed(a, 5000, 2ms), rb = Feed(b, 5000, 2ms), rc = Feed(c, 5000, 2ms);
  EXPECT_EQ(ra.fates, rb.fates);
  ASSERT_EQ(ra.released.size(), rb.released.size());
  for (std::size_t i = 0; i < ra.released.size(); ++i)
    ASSERT_EQ(ra.released[i].release, rb.released[i].release);
  EXPECT_NE(ra.fates, rc.fates);
}

TEST(ReleaseScheduler, ACutDropsWhatArrivesAndWhatIsInFlightUntilRestored) {
  ReleaseScheduler s(150ms, 0ms, 0.0, kSeed);
  std::vector<InFlight> due;
  for (std::uint32_t i = 0; i < 10; ++i) ASSERT_EQ(s.Admit(i, TimePoint{} + i * 10ms), Fate::kQueued);
  std::vector<std::uint32_t> dropped;
  EXPECT_TRUE(s.SetCut(true, &dropped));
  EXPECT_EQ(dropped.size(), 10u) << "packets in the air when the link goes are lost too";
  EXPECT_FALSE(s.NextRelease());
  EXPECT_FALSE(s.SetCut(true, &dropped)) << "already cut: no change";
  for (std::uint32_t i = 10; i < 1010; ++i) EXPECT_EQ(s.Admit(i, TimePoint{} + 100ms + i * 1ms), Fate::kCut);
  s.TakeDue(TimePoint::max(), &due);
  EXPECT_TRUE(due.empty());
  EXPECT_EQ(s.counters().cut, 1010u);
  EXPECT_TRUE(s.SetCut(false, &dropped));
  EXPECT_EQ(dropped.size(), 10u) << "restoring drops nothing";
  EXPECT_EQ(s.Admit(2000, TimePoint{} + 2s), Fate::kQueued);
  s.TakeDue(TimePoint{} + 2s + 149ms, &due);
  EXPECT_TRUE(due.empty());
  s.TakeDue(TimePoint{} + 2s + 150ms, &due);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].id, 2000u);
}

TEST(ReleaseScheduler, TakeDueReturnsOnlyWhatIsDueAndNextReleaseSaysWhen) {
  ReleaseScheduler s(100ms, 0ms, 0.0, kSeed);
  EXPECT_FALSE(s.NextRelease());
  ASSERT_EQ(s.Admit(1, TimePoint{}), Fate::kQueued);
  ASSERT_EQ(s.Admit(2, TimePoint{} + 5ms), Fate::kQueued);
  EXPECT_EQ(s.NextRelease(), TimePoint{} + 100ms);
  std::vector<InFlight> due;
  s.TakeDue(TimePoint{} + 99ms, &due);
  EXPECT_TRUE(due.empty());
  s.TakeDue(TimePoint{} + 100ms, &due);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].id, 1u);
  EXPECT_EQ(s.NextRelease(), TimePoint{} + 105ms);
  EXPECT_EQ(s.in_flight(), 1u);
  const std::vector<InFlight> rest = s.TakeAll();
  ASSERT_EQ(rest.size(), 1u);
  EXPECT_EQ(rest[0].id, 2u);
  EXPECT_EQ(s.counters().passed, 1u) << "what the program stopping hands back is not counted as passed";
  EXPECT_DOUBLE_EQ(s.counters().MeanDelayMs(), 100.0);
}

}  // namespace
}  // namespace rover::link
