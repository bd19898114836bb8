#include "rover/operator/render_schedule.hpp"

#include <gtest/gtest.h>

#include <climits>

namespace rover::op {
namespace {

constexpr int64_t kS = 1'000'000'000;

TEST(RenderSchedule, AllOffNeverRenders) {
  RenderSchedule s(0, 0.0, 0.0, 0.0);
  EXPECT_EQ(s.NextDueNs(), INT64_MAX);
  EXPECT_FALSE(s.Poll(100 * kS).any());
}

TEST(RenderSchedule, SnapshotsEveryPeriodStartingOnePeriodIn) {
  RenderSchedule s(10 * kS, 2.0, 0.0, 0.0);
  EXPECT_EQ(s.NextDueNs(), 12 * kS);
  EXPECT_FALSE(s.Poll(11 * kS).snapshot);
  EXPECT_TRUE(s.Poll(12 * kS).snapshot);
  EXPECT_FALSE(s.Poll(12 * kS).snapshot);
  EXPECT_EQ(s.NextDueNs(), 14 * kS);
}

TEST(RenderSchedule, ALatePollRendersOnceNotABurst) {
  RenderSchedule s(0, 1.0, 0.0, 0.0);
  EXPECT_TRUE(s.Poll(5 * kS + kS / 2).snapshot);  // 5.5 periods late
  EXPECT_FALSE(s.Poll(5 * kS + kS / 2).snapshot);
  EXPECT_EQ(s.NextDueNs(), 6 * kS + kS / 2);
}

TEST(RenderSchedule, VideoAndFramesRunAtTheirOwnRates) {
  RenderSchedule s(0, 0.0, 5.0, 2.0);  // video 200 ms, frames 500 ms
  int video = 0, frames = 0;
  for (int64_t t = 0; t < 2 * kS; t += 10'000'000) {  // poll every 10 ms for 2 s
    const auto due = s.Poll(t);
    video += due.video ? 1 : 0;
    frames += due.frame ? 1 : 0;
    EXPECT_FALSE(due.snapshot);
  }
  EXPECT_EQ(video, 10);
  EXPECT_EQ(frames, 4);
}

TEST(DescribeSegment, NamesIndexLineKindAndValues) {
  auto parsed = input::ParseMission("1.0 hold\n# c\n4.0 vx=0.3 wz=0.1\n0.5 estop\n");
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_EQ(DescribeSegment(*parsed, 0), "segment 1/3 (line 1): hold (stop) for 1.0 s");
  EXPECT_EQ(DescribeSegment(*parsed, 1), "segment 2/3 (line 3): drive vx=0.30 m/s wz=0.10 rad/s for 4.0 s");
  EXPECT_EQ(DescribeSegment(*parsed, 2), "segment 3/3 (line 4): engage e-stop for 0.5 s");
  EXPECT_EQ(DescribeSegment(*parsed, 3), "mission finished");
}

}  // namespace
}  // namespace rover::op
