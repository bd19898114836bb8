#include "rover/common/stats.hpp"

#include <gtest/gtest.h>

namespace rover {
namespace {

TEST(RollingStats, PercentilesByNearestRankOverRetainedWindow) {
  RollingStats stats(100);
  for (int i = 1; i <= 100; ++i) stats.Add(i);
  EXPECT_DOUBLE_EQ(stats.Percentile(50), 50);
  EXPECT_DOUBLE_EQ(stats.Percentile(99), 99);
  EXPECT_DOUBLE_EQ(stats.Percentile(100), 100);
  EXPECT_DOUBLE_EQ(stats.Max(), 100);
  // Wrap around: the oldest samples (1..10) fall out of the window.
  for (int i = 0; i < 10; ++i) stats.Add(1000);
  EXPECT_EQ(stats.Count(), 100u);
  EXPECT_DOUBLE_EQ(stats.Percentile(0), 11);
  EXPECT_DOUBLE_EQ(stats.Max(), 1000);
}

TEST(RollingStats, EmptyReportsZero) {
  RollingStats stats(4);
  EXPECT_EQ(stats.Percentile(50), 0.0);
  EXPECT_EQ(stats.Max(), 0.0);
}

TEST(RollingStatsDeathTest, ZeroCapacityIsAProgrammingError) {
  EXPECT_DEATH(RollingStats(0), "capacity > 0");
}

}  // namespace
}  // namespace rover
