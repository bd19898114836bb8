#include "rover/control/wheel_shaper.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace rover::control {
namespace {

TEST(WheelShaper, LimitsEveryWheelsChangePerCycle) {
  WheelShaper s;
  const double dt = 0.01;
  const double step = s.options().wheel_accel_limit_radps2 * dt;
  WheelVector target;
  target << 4.1, 4.1, 1.0, 1.0, -5.2, -5.2;
  WheelVector prev = WheelVector::Zero();
  for (int k = 0; k < 200; ++k) {
    const WheelVector& c = s.Step(target, false, 1.0, true, dt);
    EXPECT_LE((c - prev).cwiseAbs().maxCoeff(), step + 1e-12);
    prev = c;
  }
  EXPECT_TRUE(prev.isApprox(target));
  EXPECT_FALSE(s.limited());
  // A flip from +4.1 to -5.2 rad/s, as in a demo recording, takes 9.3 / 12 s.
  WheelVector flip = target;
  flip(4) = flip(5) = 4.1;
  s.Step(flip, false, 1.0, true, dt);
  EXPECT_TRUE(s.limited());
  EXPECT_NEAR(s.command()(4), -5.2 + step, 1e-12);
}

TEST(WheelShaper, DisabledZeroesAtOnce) {
  WheelShaper s;
  WheelVector target = WheelVector::Constant(1.0);
  for (int k = 0; k < 100; ++k) s.Step(target, false, 1.0, true, 0.01);
  EXPECT_TRUE(s.command().isApprox(target));
  EXPECT_TRUE(s.Step(target, false, 1.0, false, 0.01).isZero());
  WheelVector nan = target;
  nan(2) = std::numeric_limits<double>::quiet_NaN();
  s.Step(target, false, 1.0, true, 0.01);
  EXPECT_TRUE(s.Step(nan, false, 1.0, true, 0.01).isZero());
}

TEST(WheelShaper, StopRampsAreNotShaped) {
  WheelShaper s;
  for (int k = 0; k < 100; ++k) s.Step(WheelVector::Constant(1.0), false, 1.0, true, 0.01);
  EXPECT_TRUE(
      s.Step(WheelVector::Constant(0.2), false, 1.0, true, 0.01, false).isApprox(WheelVector::Constant(0.2)));
}

TEST(WheelShaper, SingularFlagHasHysteresis) {
  WheelShaper s;
  const WheelVector z = WheelVector::Zero();
  s.Step(z, false, 0.5, true, 0.01);
  EXPECT_FALSE(s.singular());
  s.Step(z, true, 0.005, true, 0.01);
  EXPECT_TRUE(s.singular());
  // Just above the model's tolerance (0.01) but below the exit threshold: stays set.
  s.Step(z, false, 0.015, true, 0.01);
  EXPECT_TRUE(s.singular());
  s.Step(z, false, 0.029, true, 0.01);
  EXPECT_TRUE(s.singular());
  s.Step(z, false, 0.031, true, 0.01);
  EXPECT_FALSE(s.singular());
}

}  // namespace
}  // namespace rover::control
