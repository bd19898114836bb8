// The motors between setpoint and simulator (rover/sim/drivetrain.hpp): the lag, the
// drive's own acceleration limit, the brake, the rate clamp.
#include "rover/sim/drivetrain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rover::sim {
namespace {

model::WheelRates All(double v) { return model::WheelRates::Constant(v); }

// A slow speed loop (20 ms) against the 20 rad/s^2 limit, so that lag and limit each
// show; the default is faster (5 ms).
DrivetrainOptions Slow() {
  DrivetrainOptions o;
  o.time_constant_s = 0.02;
  return o;
}

TEST(Drivetrain, LagReaches63PercentInOneTimeConstant) {
  // 0.2 rad/s: the lag's initial slope (0.2 / 0.02 = 10 rad/s^2) is below the 20 rad/s^2
  // limit, so the lag alone shapes the response.
  for (const double dt_s : {0.001, 0.005}) {
    Drivetrain motors{Slow()};
    const int steps = static_cast<int>(std::lround(0.02 / dt_s));
    for (int k = 0; k < steps; ++k) motors.Step(All(0.2), true, dt_s);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(motors.Rates()(i), 0.2 * (1.0 - std::exp(-1.0)), 1e-9) << "dt " << dt_s;
    }
  }
}

TEST(Drivetrain, NotAtTheSetpointAfterOneStep) {
  Drivetrain motors{Slow()};
  motors.Step(All(1.0), true, 0.005);
  EXPECT_GT(motors.Rates()(0), 0.0);
  EXPECT_LT(motors.Rates()(0), 0.5);
}

TEST(Drivetrain, AccelerationLimitHolds) {
  Drivetrain motors{Slow()};
  const double dt_s = 0.005;
  model::WheelRates setpoint = All(5.0);
  setpoint(1) = -5.0;
  model::WheelRates previous = motors.Rates();
  for (int k = 1; k <= 20; ++k) {
    motors.Step(setpoint, true, dt_s);
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(std::abs(motors.Rates()(i) - previous(i)), 20.0 * dt_s + 1e-12) << "step " << k;
    }
    previous = motors.Rates();
  }
  // Far from the setpoint the lag asks for more than the limit: the ramp is exactly 20 rad/s^2.
  EXPECT_NEAR(motors.Rates()(0), 2.0, 1e-9);
  EXPECT_NEAR(motors.Rates()(1), -2.0, 1e-9);
  for (int k = 0; k < 400; ++k) motors.Step(setpoint, true, dt_s);
  EXPECT_NEAR(motors.Rates()(0), 5.0, 1e-6);
}

TEST(Drivetrain, DisableBrakesToZeroAtTheLimit) {
  Drivetrain motors{Slow()};
  model::WheelRates setpoint = All(4.0);
  setpoint(3) = -4.0;
  for (int k = 0; k < 400; ++k) motors.Step(setpoint, true, 0.005);
  ASSERT_NEAR(motors.Rates()(0), 4.0, 1e-6);
  // 4 rad/s at 20 rad/s^2: 0.2 s, whatever the (ignored) setpoint says.
  for (int k = 1; k <= 40; ++k) {
    motors.Step(setpoint, false, 0.005);
    const double expected = std::max(0.0, 4.0 - 20.0 * 0.005 * k);
    EXPECT_NEAR(motors.Rates()(0), expected, 1e-6) << "step " << k;
    EXPECT_NEAR(motors.Rates()(3), -expected, 1e-6) << "step " << k;
  }
  motors.Step(setpoint, false, 0.005);
  EXPECT_EQ(motors.Rates(), model::WheelRates::Zero());
}

TEST(Drivetrain, ClampsTheRateAndIgnoresNonFiniteSetpoints) {
  DrivetrainOptions options;
  options.time_constant_s = 0.0;
  options.accel_limit_radps2 = 1e6;
  options.rate_limit_radps = 8.0;
  Drivetrain motors(options);
  model::WheelRates setpoint = All(100.0);
  setpoint(2) = std::numeric_limits<double>::quiet_NaN();
  setpoint(4) = -std::numeric_limits<double>::infinity();
  motors.Step(setpoint, true, 0.005);
  EXPECT_EQ(motors.Rates()(0), 8.0);
  EXPECT_EQ(motors.Rates()(2), 0.0);
  EXPECT_EQ(motors.Rates()(4), 0.0);
  // A bad step length moves nothing.
  motors.Step(All(0.0), true, -1.0);
  EXPECT_EQ(motors.Rates()(0), 8.0);
}

}  // namespace
}  // namespace rover::sim
