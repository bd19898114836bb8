// The vehicle's assistance on hand-made cycle outputs: the prediction rate, what the
// memory takes, and the speed limit only with speed assistance on.
#include "rover/vehicle/assistance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rover::vehicle {
namespace {

CycleOutput Driving(double stamp_s, double v_mps) {
  CycleOutput out;
  out.sensor_seq = static_cast<uint64_t>(stamp_s * 200.0) + 1;
  out.sensor_stamp_s = stamp_s;
  out.estimate.valid = true;
  out.estimate.velocity_valid = true;
  out.estimate.v_O_H_mps = {v_mps, 0.0};
  out.control.limited[model::kVx] = v_mps;
  return out;
}

TEST(Assistance, StatesEvery20MsMakeFivePredictionsASecond) {
  const VehicleConfig config;
  Assistance a(config);
  int due = 0;
  for (int k = 0; k <= 500; ++k) due += a.Observe(Driving(0.02 * k, 0.3)) ? 1 : 0;  // 10 s
  EXPECT_EQ(due, 51);
  EXPECT_NEAR(a.memory().origin_m().x(), 3.0, 1e-9);
  // A stamp going back (another plant's clock, a restart) is not integrated.
  EXPECT_FALSE(a.Observe(Driving(1.0, 0.3)));
  EXPECT_NEAR(a.memory().origin_m().x(), 3.0, 1e-9);
}

TEST(Assistance, TheSpeedLimitComesOnlyWithSpeedAssistance) {
  VehicleConfig config;
  config.assist.stability_warn = 1.1;  // flat ground (stability 1) is "low": it would slow
  config.assist.stability_critical = 0.0;
  for (const bool on : {false, true}) {
    config.assist.speed_assist = on;
    Assistance a(config);
    for (int k = 0; k <= 100; ++k) {
      if (a.Observe(Driving(0.02 * k, 0.3))) a.Predict(Driving(0.02 * k, 0.3), assist::Pose2{});
    }
    ASSERT_TRUE(a.prediction().valid);
    EXPECT_EQ(std::isinf(a.speed_limit().vx_max_mps), !on) << on;
  }
}

TEST(Assistance, APredictionRateOfZeroNeverPredicts) {
  VehicleConfig config;
  config.assist.prediction_rate_hz = 0.0;
  Assistance a(config);
  for (int k = 0; k <= 100; ++k) EXPECT_FALSE(a.Observe(Driving(0.02 * k, 0.3)));
  EXPECT_TRUE(a.memory().seeded());  // the memory still follows the estimate
}

}  // namespace
}  // namespace rover::vehicle
