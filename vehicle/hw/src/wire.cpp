#include "rover/hw/wire.hpp"

#include <cmath>

namespace rover::hw {
namespace {

void ToWire(const Eigen::Vector3d& v, msg::Vector3* out) {
  out->x(v.x());
  out->y(v.y());
  out->z(v.z());
}

Eigen::Vector3d FromWire(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

void ToWire(const ImuSample& s, msg::ImuSample* out) {
  out->valid(s.valid);
  ToWire(s.gyro_radps, &out->gyro_radps());
  ToWire(s.accel_mps2, &out->accel_mps2());
  out->sample_age_s(s.sample_age_s);
  out->integrals_valid(s.integrals_valid);
  ToWire(s.gyro_integral_rad, &out->gyro_integral_rad());
  ToWire(s.accel_integral_mps, &out->accel_integral_mps());
}

ImuSample FromWire(const msg::ImuSample& s) {
  ImuSample out;
  out.valid = s.valid();
  out.gyro_radps = FromWire(s.gyro_radps());
  out.accel_mps2 = FromWire(s.accel_mps2());
  out.sample_age_s = s.sample_age_s();
  out.integrals_valid = s.integrals_valid();
  out.gyro_integral_rad = FromWire(s.gyro_integral_rad());
  out.accel_integral_mps = FromWire(s.accel_integral_mps());
  return out;
}

}  // namespace

void ToWire(const SensorFrame& frame, const std::string& vehicle_id, msg::SensorFrame* out) {
  out->vehicle_id(vehicle_id);
  // A stamp in seconds since the epoch resolves about 0.24 us in a double: far below
  // what a frame's dt needs; rounded, not truncated, so that a round trip is stable.
  out->stamp_ns(static_cast<int64_t>(std::llround(frame.stamp_s * 1e9)));
  out->seq(frame.seq);
  ToWire(frame.body_imu, &out->imu_body());
  ToWire(frame.front_imu, &out->imu_front());
  ToWire(frame.rear_imu, &out->imu_rear());
  out->wheels_valid(frame.wheels.valid);
  out->wheel_angle_rad(frame.wheels.angle_rad);
  out->wheel_rate_radps(frame.wheels.rate_radps);
  out->joint_encoders_valid()[0] = frame.front_joints.valid;
  out->joint_encoders_valid()[1] = frame.rear_joints.valid;
  out->joint_alpha_rad()[0] = frame.front_joints.alpha_rad;
  out->joint_alpha_rad()[1] = frame.rear_joints.alpha_rad;
  out->joint_beta_rad()[0] = frame.front_joints.beta_rad;
  out->joint_beta_rad()[1] = frame.rear_joints.beta_rad;
}

SensorFrame FromWire(const msg::SensorFrame& in) {
  SensorFrame out;
  out.stamp_s = static_cast<double>(in.stamp_ns()) * 1e-9;
  out.seq = in.seq();
  out.body_imu = FromWire(in.imu_body());
  out.front_imu = FromWire(in.imu_front());
  out.rear_imu = FromWire(in.imu_rear());
  out.wheels.valid = in.wheels_valid();
  out.wheels.angle_rad = in.wheel_angle_rad();
  out.wheels.rate_radps = in.wheel_rate_radps();
  out.front_joints.valid = in.joint_encoders_valid()[0];
  out.rear_joints.valid = in.joint_encoders_valid()[1];
  out.front_joints.alpha_rad = in.joint_alpha_rad()[0];
  out.rear_joints.alpha_rad = in.joint_alpha_rad()[1];
  out.front_joints.beta_rad = in.joint_beta_rad()[0];
  out.rear_joints.beta_rad = in.joint_beta_rad()[1];
  return out;
}

void ToWire(const WheelSetpoint& setpoint, const std::string& vehicle_id, msg::WheelCommand* out) {
  out->vehicle_id(vehicle_id);
  out->stamp_ns(setpoint.stamp_ns);
  out->seq(setpoint.seq);
  out->enable(setpoint.enable);
  out->wheel_rate_radps(setpoint.wheel_rate_radps);
}

WheelSetpoint FromWire(const msg::WheelCommand& in) {
  WheelSetpoint out;
  out.stamp_ns = in.stamp_ns();
  out.seq = in.seq();
  out.enable = in.enable();
  out.wheel_rate_radps = in.wheel_rate_radps();
  return out;
}

}  // namespace rover::hw
