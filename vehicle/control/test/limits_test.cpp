#include "rover/control/limits.hpp"

#include <gtest/gtest.h>

namespace rover::control {
namespace {

TEST(RateLimit, AcceleratesAndDeceleratesAtTheirOwnRates) {
  TwistLimits limits;
  Twist cur = Twist::Zero();
  Twist tgt = Twist::Zero();
  tgt[model::kVx] = 1.0;
  cur = RateLimit(cur, tgt, 0.1, limits, false);
  EXPECT_NEAR(cur[model::kVx], 0.08, 1e-12);  // 0.8 m/s^2
  cur[model::kVx] = 1.0;
  tgt[model::kVx] = 0.0;
  EXPECT_NEAR(RateLimit(cur, tgt, 0.1, limits, false)[model::kVx], 0.85, 1e-12);  // 1.5 m/s^2
  EXPECT_NEAR(RateLimit(cur, tgt, 0.01, limits, true)[model::kVx], 0.5, 1e-12);   // 50 m/s^2
}

TEST(RateLimit, ReversingBrakesThroughZeroFirst) {
  TwistLimits limits;
  Twist cur = Twist::Zero();
  cur[model::kVx] = 0.01;
  Twist tgt = Twist::Zero();
  tgt[model::kVx] = -1.0;
  EXPECT_EQ(RateLimit(cur, tgt, 0.01, limits, false)[model::kVx], 0.0);
  cur[model::kVx] = 0.5;
  EXPECT_NEAR(RateLimit(cur, tgt, 0.01, limits, false)[model::kVx], 0.485, 1e-12);
}

TEST(ClampToLimits, ClampsEachAxisAndFlagsIt) {
  TwistLimits limits;
  Twist t = Twist::Zero();
  t[model::kWz] = -3.0;
  const auto r = ClampToLimits(t, limits);
  EXPECT_TRUE(r.clamped);
  EXPECT_EQ(r.twist[model::kWz], -1.0);
  t[model::kWz] = 1.0;  // exactly at the limit
  EXPECT_FALSE(ClampToLimits(t, limits).clamped);
}

}  // namespace
}  // namespace rover::control
