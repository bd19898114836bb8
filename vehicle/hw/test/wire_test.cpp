#include "rover/hw/wire.hpp"

#include <gtest/gtest.h>

namespace rover::hw {
namespace {

SensorFrame AFrame() {
  SensorFrame f;
  f.stamp_s = 1766393621.123455;  // an epoch-scale stamp
  f.seq = 42;
  f.body_imu = {true, {0.1, 0.2, 0.3}, {0.4, 0.5, 9.8}};
  f.front_imu = {false, {1.1, 1.2, 1.3}, {1.4, 1.5, 1.6}};
  f.rear_imu = {true, {2.1, 2.2, 2.3}, {2.4, 2.5, 2.6}, true, {3.1, 3.2, 3.3}, {3.4, 3.5, 3.6}, 0.004};
  f.wheels.valid = true;
  for (std::size_t i = 0; i < 6; ++i) {
    f.wheels.angle_rad[i] = 0.5 * static_cast<double>(i);
    f.wheels.rate_radps[i] = -0.25 * static_cast<double>(i);
  }
  f.front_joints = {true, 0.11, -0.12};
  f.rear_joints = {false, 0.21, -0.22};
  return f;
}

TEST(Wire, SensorFrameRoundTripKeepsEveryDeviceAndItsOwnValidity) {
  const SensorFrame in = AFrame();
  msg::SensorFrame wire;
  ToWire(in, "rover7", &wire);
  EXPECT_EQ(wire.vehicle_id(), "rover7");
  EXPECT_EQ(wire.seq(), 42u);
  // A double holds an epoch-scale stamp to about 0.24 us.
  EXPECT_NEAR(static_cast<double>(wire.stamp_ns() - 1766393621123455000LL), 0.0, 500.0);
  EXPECT_TRUE(wire.wheels_valid());
  EXPECT_TRUE(wire.joint_encoders_valid()[0]);
  EXPECT_FALSE(wire.joint_encoders_valid()[1]);
  const SensorFrame out = FromWire(wire);
  EXPECT_NEAR(out.stamp_s, in.stamp_s, 1e-6);
  EXPECT_EQ(out.seq, in.seq);
  EXPECT_EQ(out.dt_s, 0.0);  // the vehicle derives it from the stamps
  EXPECT_EQ(out.body_imu.valid, true);
  EXPECT_EQ(out.front_imu.valid, false);
  EXPECT_EQ(out.rear_imu.gyro_radps, in.rear_imu.gyro_radps);
  EXPECT_EQ(out.rear_imu.accel_mps2, in.rear_imu.accel_mps2);
  EXPECT_TRUE(out.rear_imu.integrals_valid);
  EXPECT_EQ(out.rear_imu.gyro_integral_rad, in.rear_imu.gyro_integral_rad);
  EXPECT_EQ(out.rear_imu.accel_integral_mps, in.rear_imu.accel_integral_mps);
  EXPECT_EQ(out.rear_imu.sample_age_s, 0.004);
  EXPECT_EQ(out.body_imu.sample_age_s, 0.0);
  EXPECT_FALSE(out.body_imu.integrals_valid);
  EXPECT_EQ(out.wheels.angle_rad, in.wheels.angle_rad);
  EXPECT_EQ(out.wheels.rate_radps, in.wheels.rate_radps);
  EXPECT_TRUE(out.front_joints.valid);
  EXPECT_FALSE(out.rear_joints.valid);
  EXPECT_EQ(out.front_joints.alpha_rad, 0.11);
  EXPECT_EQ(out.rear_joints.beta_rad, -0.22);
}

TEST(Wire, InvalidWheelsStayInvalid) {
  SensorFrame in = AFrame();
  in.wheels.valid = false;
  msg::SensorFrame wire;
  ToWire(in, "rover1", &wire);
  EXPECT_FALSE(FromWire(wire).wheels.valid);
}

TEST(Wire, WheelSetpointRoundTrip) {
  WheelSetpoint in;
  in.stamp_ns = 123456789;
  in.seq = 9;
  in.enable = true;
  in.wheel_rate_radps = {1, -2, 3, -4, 5, -6};
  msg::WheelCommand wire;
  ToWire(in, "rover1", &wire);
  EXPECT_EQ(wire.vehicle_id(), "rover1");
  const WheelSetpoint out = FromWire(wire);
  EXPECT_EQ(out.stamp_ns, in.stamp_ns);
  EXPECT_EQ(out.seq, in.seq);
  EXPECT_EQ(out.enable, in.enable);
  EXPECT_EQ(out.wheel_rate_radps, in.wheel_rate_radps);
}

}  // namespace
}  // namespace rover::hw
