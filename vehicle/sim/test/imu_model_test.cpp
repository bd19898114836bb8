// The out-of-the-box IMU model (rover/sim/imu_model.hpp) as the simulator uses it.
#include "rover/sim/imu_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rover/common/units.hpp"
#include "rover/sim/simulator.hpp"

namespace rover::sim {
namespace {

SimOptions Flat(std::uint32_t seed, std::uint32_t unit_seed) {
  SimOptions o;
  o.course = BuiltinCourse("flat").value();
  o.seed = seed;
  o.imu_unit_seed = unit_seed;
  return o;
}

// The datasheet's zero-rate offset (+-1 deg/s) is the unit's: over twenty units the
// body gyro reads that spread at rest; the calibrated profile leaves a residual 17x
// smaller. The same unit in another run (another seed) keeps its offset up to the
// turn-on change.
TEST(sim_ImuModel, DatasheetOffsetsAreTheUnitsAndLargerThanACalibratedResidual) {
  double sum_sq_raw = 0.0;
  double sum_sq_calibrated = 0.0;
  double sum_sq_accel = 0.0;
  for (std::uint32_t unit = 1; unit <= 20; ++unit) {
    Simulator raw(Flat(1, unit));
    sum_sq_raw += raw.LatestSensors().body_imu.gyro_radps.squaredNorm() / 3.0;
    const Eigen::Vector3d f = raw.LatestSensors().front_imu.accel_mps2;
    sum_sq_accel += (f.x() * f.x() + f.y() * f.y()) / 2.0;  // level: x, y are offset
    SimOptions o = Flat(1, unit);
    UseCalibratedSensors(&o);
    Simulator calibrated(o);
    sum_sq_calibrated += calibrated.LatestSensors().body_imu.gyro_radps.squaredNorm() / 3.0;
    Simulator same_unit(Flat(7, unit));
    const Eigen::Vector3d d =
        same_unit.LatestSensors().body_imu.gyro_radps - raw.LatestSensors().body_imu.gyro_radps;
    EXPECT_LT(d.norm(), 0.01) << "unit " << unit;  // turn-on change 1e-3 rad/s + noise
  }
  const double rms_raw = std::sqrt(sum_sq_raw / 20.0);
  EXPECT_GT(rms_raw, DegToRad(0.5));
  EXPECT_LT(rms_raw, DegToRad(2.0));
  EXPECT_LT(std::sqrt(sum_sq_calibrated / 20.0), DegToRad(0.2));
  // 20 mg zero-g offset plus the board's 0.5 deg misalignment and 0.5 % cross-axis.
  const double rms_accel = std::sqrt(sum_sq_accel / 20.0);
  EXPECT_GT(rms_accel, 0.1);
  EXPECT_LT(rms_accel, 0.45);
}

// An IMU rolled 90 deg in its mounting sees gravity on its y axis.
TEST(sim_ImuModel, SamplesAreInTheMountedAxes) {
  SimOptions o = Flat(1, 1);
  o.sensor_noise = false;
  o.imu_mounting[1].rpy_FI_rad = {kPi / 2.0, 0.0, 0.0};
  Simulator sim(o);
  const Eigen::Vector3d f = sim.LatestSensors().front_imu.accel_mps2;
  EXPECT_NEAR(f.x(), 0.0, 1e-9);
  EXPECT_NEAR(f.y(), 9.8, 1e-9);
  EXPECT_NEAR(f.z(), 0.0, 1e-9);
  EXPECT_NEAR(sim.LatestSensors().body_imu.accel_mps2.z(), 9.8, 1e-9);
}

// Spinning in place, an IMU 0.2 m to the side of O measures the centripetal
// acceleration of its own point, w^2 r toward the axis; the one at O does not.
TEST(sim_ImuModel, ALeverArmAddsTheCentripetalAccelerationOfTheImusPoint) {
  SimOptions o = Flat(1, 1);
  o.sensor_noise = false;
  o.imu_mounting[0].p_FI_F_m = {0.0, 0.2, 0.0};
  Simulator sim(o);
  const double wz = 0.5;  // rad/s
  const double d = o.geometry.half_track_m;
  const double w_wheel = wz * d / o.geometry.wheel_radius_m;
  model::WheelRates cmd;
  cmd << w_wheel, -w_wheel, w_wheel, -w_wheel, w_wheel, -w_wheel;  // right forward, left back
  for (int k = 0; k < 400; ++k) ASSERT_EQ(sim.Step(cmd, 0.005), StepStatus::kOk);
  const double yaw_rate = sim.LatestSensors().body_imu.gyro_radps.z();
  EXPECT_NEAR(yaw_rate, wz, 1e-6);
  EXPECT_NEAR(sim.LatestSensors().body_imu.accel_mps2.y(), -yaw_rate * yaw_rate * 0.2, 2e-3);
  EXPECT_NEAR(sim.LatestSensors().front_imu.accel_mps2.y(), 0.0, 2e-3);
}

// An IMU sampled one frame early reports the previous frame's rate.
TEST(sim_ImuModel, ATimeOffsetDelaysTheSample) {
  SimOptions exact = Flat(1, 1);
  exact.sensor_noise = false;
  exact.course = BuiltinCourse("step40").value();
  exact.imu_time_offset_s = {0.0, 0.0, 0.0};
  SimOptions late = exact;
  late.imu_time_offset_s = {0.0, 0.005, 0.0};
  Simulator a(exact);
  Simulator b(late);
  const model::WheelRates cmd = model::WheelRates::Constant(1.25);
  Eigen::Vector3d previous = a.LatestSensors().front_imu.gyro_radps;
  double largest = 0.0;
  for (int k = 0; k < 1500; ++k) {
    ASSERT_EQ(a.Step(cmd, 0.005), StepStatus::kOk);
    ASSERT_EQ(b.Step(cmd, 0.005), StepStatus::kOk);
    if (k > 0) {
      EXPECT_LT((b.LatestSensors().front_imu.gyro_radps - previous).norm(), 1e-9) << k;
    }
    largest = std::max(largest, (a.LatestSensors().front_imu.gyro_radps - previous).norm());
    previous = a.LatestSensors().front_imu.gyro_radps;
  }
  EXPECT_GT(largest, 0.05);  // the pod pitched: the delay was visible
}

// Count-differencing wheel rates: exactly zero at rest, the actual rate on average while
// rolling, within one count per frame of it in every frame.
TEST(sim_ImuModel, WheelRatesComeFromEncoderCounts) {
  SimOptions o = Flat(3, 1);
  Simulator sim(o);
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(sim.Step(model::WheelRates::Zero(), 0.005), StepStatus::kOk);
    for (double r : sim.LatestSensors().wheels.rate_radps) EXPECT_EQ(r, 0.0);
  }
  const double quantum_radps = 2.0 * kPi / o.wheel_encoder_counts_per_rev / 0.005;
  double sum = 0.0;
  for (int k = 0; k < 400; ++k) {
    ASSERT_EQ(sim.Step(model::WheelRates::Constant(1.25), 0.005), StepStatus::kOk);
    const double r = sim.LatestSensors().wheels.rate_radps[0];
    EXPECT_LE(std::abs(r - 1.25), quantum_radps + 1e-9);
    sum += r;
  }
  EXPECT_NEAR(sum / 400.0, 1.25, quantum_radps / 100.0);
}

// Rolling shakes the IMUs (wheel-induced vibration); standing does not.
TEST(sim_ImuModel, RollingWheelsShakeTheAccelerometers) {
  auto spread = [](double rate) {
    Simulator sim(Flat(5, 1));
    std::vector<double> z;
    for (int k = 0; k < 800; ++k) {
      EXPECT_EQ(sim.Step(model::WheelRates::Constant(rate), 0.005), StepStatus::kOk);
      if (k >= 400) z.push_back(sim.LatestSensors().front_imu.accel_mps2.z());
    }
    double mean = 0.0;
    for (double v : z) mean += v / static_cast<double>(z.size());
    double var = 0.0;
    for (double v : z) var += (v - mean) * (v - mean) / static_cast<double>(z.size());
    return std::sqrt(var);
  };
  const double at_rest = spread(0.0);
  const double rolling = spread(1.25);
  EXPECT_LT(at_rest, 0.05);           // white noise only: 1.72e-3 * sqrt(200) = 0.024
  EXPECT_GT(rolling, 2.0 * at_rest);  // 0.15 m/s^2 per rad/s: 0.19 amplitude
}

}  // namespace
}  // namespace rover::sim
