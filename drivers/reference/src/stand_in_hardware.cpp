#include "stand_in_hardware.hpp"

#include "rover/common/clock.hpp"

namespace rover::driver {
namespace {

// Standard gravity [m/s^2]: a level IMU at rest measures this specific force upwards.
constexpr double kGravityMps2 = 9.80665;

void LevelAtRest(double elapsed_s, hw::ImuSample* imu) {
  imu->valid = true;
  imu->gyro_radps.setZero();
  imu->accel_mps2 = {0.0, 0.0, kGravityMps2};
  // A real driver sums every sample it reads, rate times its period (docs/DRIVERS.md):
  // at rest that is gravity times the time since the start.
  imu->integrals_valid = true;
  imu->gyro_integral_rad.setZero();
  imu->accel_integral_mps = elapsed_s * imu->accel_mps2;
}

}  // namespace

Status StandInHardware::Open() { return Status::Ok(); }

void StandInHardware::Read(hw::SensorFrame* frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int64_t now_ns = SystemClock::Instance().MonotonicNs();
  const double dt_s = last_read_ns_ == 0 ? 0.0 : NsToS(now_ns - last_read_ns_);
  last_read_ns_ = now_ns;
  elapsed_s_ += dt_s;
  LevelAtRest(elapsed_s_, &frame->body_imu);
  LevelAtRest(elapsed_s_, &frame->front_imu);
  LevelAtRest(elapsed_s_, &frame->rear_imu);
  for (std::size_t w = 0; w < angle_rad_.size(); ++w) angle_rad_[w] += commanded_radps_[w] * dt_s;
  frame->wheels.valid = true;
  frame->wheels.angle_rad = angle_rad_;
  frame->wheels.rate_radps = commanded_radps_;
  // front_joints / rear_joints: not fitted, so left invalid (as the loop set them).
}

void StandInHardware::WriteWheelRates(const WheelRates& rates_radps) {
  std::lock_guard<std::mutex> lock(mutex_);
  commanded_radps_ = rates_radps;
}

}  // namespace rover::driver
