// The at-rest IMU calibration and the frame correction (rover/estimator/imu_calibration.hpp)
// on the simulator's out-of-the-box IMUs.
#include "rover/estimator/imu_calibration.hpp"

#include <gtest/gtest.h>

#include <string>

#include "rover/common/units.hpp"
#include "flat_ground.hpp"
#include "rover/sim/simulator.hpp"

namespace rover::estimator {
namespace {

using testing::Flat;
using testing::kDt;

// Standing still for the start-up time, each gyro's offset (up to several deg/s raw) is
// known to the noise's share of the average; corrected, the gyros read almost nothing.
TEST(estimator_ImuCalibrator, StartUpAverageFindsEachGyroOffset) {
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    sim::Simulator sim(Flat(seed));
    ImuCalibrator calibrator;
    ImuCalibration cal;
    int frames = 0;
    while (calibrator.Add(sim.LatestSensors(), &cal) != ImuCalibrator::Phase::kReady) {
      EXPECT_STREQ(calibrator.Reason(), "calibrating the IMUs: keep the rover still");
      ASSERT_EQ(sim.Step(model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
      ASSERT_LT(++frames, 1000);
    }
    EXPECT_NEAR(frames * kDt, 1.0, 2 * kDt);
    EXPECT_STREQ(calibrator.Reason(), "");
    double raw_max = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_LT((cal.gyro_bias_I_radps[k] - sim.Imu(k).GyroBias()).norm(), 1e-3)
          << "seed " << seed << " imu " << k;
      raw_max = std::max(raw_max, sim.Imu(k).GyroBias().norm());
    }
    ASSERT_EQ(sim.Step(model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
    hw::SensorFrame f = sim.LatestSensors();
    CorrectFrame(cal, &f);
    EXPECT_LT(f.body_imu.gyro_radps.norm(), 0.02);
    EXPECT_GT(raw_max, 0.01);  // there was an offset to find
  }
}

// Wheels turning, or the rover knocked, during the average: it starts again and says so.
TEST(estimator_ImuCalibrator, MovingDuringCalibrationRestartsItAndSaysSo) {
  sim::Simulator sim(Flat(3));
  ImuCalibrator calibrator;
  ImuCalibration cal;
  for (int k = 0; k < 100; ++k) {  // 0.5 s still ...
    ASSERT_EQ(calibrator.Add(sim.LatestSensors(), &cal), ImuCalibrator::Phase::kCalibrating);
    ASSERT_EQ(sim.Step(model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
  }
  EXPECT_EQ(calibrator.restarts(), 0);
  for (int k = 0; k < 100; ++k) {  // ... then driven for 0.5 s
    ASSERT_EQ(calibrator.Add(sim.LatestSensors(), &cal), ImuCalibrator::Phase::kCalibrating);
    ASSERT_EQ(sim.Step(model::WheelRates::Constant(1.0), kDt), sim::StepStatus::kOk);
  }
  EXPECT_GE(calibrator.restarts(), 1);
  EXPECT_EQ(std::string(calibrator.Reason()),
            "IMU calibration: the rover moved; calibrating again, keep it still");
  // A knock with the wheels still: one gyro sample far from the others.
  for (int k = 0; k < 150; ++k) ASSERT_EQ(sim.Step(model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
  const int before = calibrator.restarts();
  for (int k = 0; k < 60; ++k) {
    ASSERT_EQ(sim.Step(model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
    hw::SensorFrame f = sim.LatestSensors();
    if (k == 50) f.front_imu.gyro_radps.x() += 0.2;
    EXPECT_EQ(calibrator.Add(f, &cal), ImuCalibrator::Phase::kCalibrating);
  }
  EXPECT_EQ(calibrator.restarts(), before + 1);
  int frames = 0;
  while (calibrator.Add(sim.LatestSensors(), &cal) != ImuCalibrator::Phase::kReady) {
    ASSERT_EQ(sim.Step(model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
    ASSERT_LT(++frames, 1000);
  }
  EXPECT_LT((cal.gyro_bias_I_radps[1] - sim.Imu(1).GyroBias()).norm(), 1e-3);
}

// Once ready, standing still refines the offsets slowly (they drift with temperature);
// driving leaves them alone.
TEST(estimator_ImuCalibrator, OffsetsFollowADriftWhileStanding) {
  sim::Simulator sim(Flat(4));
  ImuCalibrator calibrator;
  ImuCalibration cal;
  while (calibrator.Add(sim.LatestSensors(), &cal) != ImuCalibrator::Phase::kReady) {
    ASSERT_EQ(sim.Step(model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
  }
  const Eigen::Vector3d start = cal.gyro_bias_I_radps[0];
  const Eigen::Vector3d drift(0.004, -0.003, 0.002);  // rad/s, within the rest test
  for (int k = 0; k < 2000; ++k) {                    // 10 s driving: no refinement
    ASSERT_EQ(sim.Step(model::WheelRates::Constant(1.0), kDt), sim::StepStatus::kOk);
    hw::SensorFrame f = sim.LatestSensors();
    f.body_imu.gyro_radps += drift;
    calibrator.Add(f, &cal);
  }
  EXPECT_LT((cal.gyro_bias_I_radps[0] - start).norm(), 1e-9);
  for (int k = 0; k < 12000; ++k) {  // 60 s standing: three time constants
    ASSERT_EQ(sim.Step(model::WheelRates::Zero(), kDt), sim::StepStatus::kOk);
    hw::SensorFrame f = sim.LatestSensors();
    f.body_imu.gyro_radps += drift;
    calibrator.Add(f, &cal);
  }
  const Eigen::Vector3d followed = cal.gyro_bias_I_radps[0] - start;
  EXPECT_LT((followed - drift).norm(), 0.15 * drift.norm()) << followed.transpose();
}

// A rotated IMU with a lever arm, corrected with its mounting, reads what an IMU at the
// frame's reference point in the frame's axes reads (spinning in place: the lever arm's
// centripetal acceleration is taken out).
TEST(estimator_ImuCalibrator, CorrectFrameUndoesTheMounting) {
  sim::SimOptions exact = Flat(1);
  exact.sensor_noise = false;
  sim::SimOptions mounted = exact;
  hw::ImuMounting m;
  m.rpy_FI_rad = {0.1, -0.2, 1.5};
  m.p_FI_F_m = {0.05, 0.15, 0.03};
  mounted.imu_mounting = {m, m, m};
  sim::Simulator a(exact);
  sim::Simulator b(mounted);
  ImuCalibration cal;
  cal.mounting = {m, m, m};
  model::WheelRates spin;
  spin << 0.6, -0.6, 0.6, -0.6, 0.6, -0.6;
  for (int k = 0; k < 600; ++k) {
    ASSERT_EQ(a.Step(spin, kDt), sim::StepStatus::kOk);
    ASSERT_EQ(b.Step(spin, kDt), sim::StepStatus::kOk);
  }
  hw::SensorFrame f = b.LatestSensors();
  EXPECT_GT((f.front_imu.accel_mps2 - a.LatestSensors().front_imu.accel_mps2).norm(), 1.0);
  CorrectFrame(cal, &f);
  const hw::SensorFrame& ref = a.LatestSensors();
  EXPECT_LT((f.body_imu.gyro_radps - ref.body_imu.gyro_radps).norm(), 1e-9);
  EXPECT_LT((f.body_imu.accel_mps2 - ref.body_imu.accel_mps2).norm(), 1e-3);
  EXPECT_LT((f.rear_imu.accel_mps2 - ref.rear_imu.accel_mps2).norm(), 1e-3);
}

// Three IMUs sampled 0, 2 and 4 ms before each frame (the simulator's default) disagree
// by a fraction of a frame's change; aligned, each reads what IMUs sampled together 4 ms
// before the frame read (exactly for a rate that changes linearly: the interpolation of
// an already interpolated sample is exact there).
TEST(estimator_ImuAligner, BringsTheThreeSamplesToTheOldestInstant) {
  sim::SimOptions o = Flat(1);
  o.sensor_noise = false;
  sim::SimOptions together = o;
  together.imu_time_offset_s = {0.004, 0.004, 0.004};
  sim::Simulator apart(o);
  sim::Simulator same(together);
  ImuAligner aligner;
  model::WheelRates rates = model::WheelRates::Zero();
  double before = 0.0;
  double after = 0.0;
  for (int k = 0; k < 400; ++k) {
    // A turn on the spot whose rate grows every frame (right wheels forward).
    const double w = 0.004 * k;
    rates << w, -w, w, -w, w, -w;
    ASSERT_EQ(apart.Step(rates, kDt), sim::StepStatus::kOk);
    ASSERT_EQ(same.Step(rates, kDt), sim::StepStatus::kOk);
    hw::SensorFrame f = apart.LatestSensors();
    ASSERT_DOUBLE_EQ(f.front_imu.sample_age_s, 0.002);
    const hw::SensorFrame& ref = same.LatestSensors();
    aligner.Align(&f);
    if (k == 0) continue;  // no previous sample to interpolate toward
    EXPECT_DOUBLE_EQ(f.body_imu.sample_age_s, 0.004);
    if (k < 50) continue;  // the motors' lag settles into the ramp
    before = std::max(before, (apart.LatestSensors().body_imu.gyro_radps - ref.body_imu.gyro_radps).norm());
    after = std::max({after, (f.body_imu.gyro_radps - ref.body_imu.gyro_radps).norm(),
                      (f.front_imu.gyro_radps - ref.front_imu.gyro_radps).norm(),
                      (f.rear_imu.gyro_radps - ref.rear_imu.gyro_radps).norm()});
  }
  EXPECT_GT(before, 1e-3);
  EXPECT_LT(after, 1e-6);
}

// An IMU that dropped out has no previous sample: its first sample back stays as read.
TEST(estimator_ImuAligner, AfterADropoutTheFirstSampleStaysAsRead) {
  ImuAligner aligner;
  hw::SensorFrame f;
  f.dt_s = kDt;
  f.body_imu = {true, {0.0, 0.0, 0.0}, {0.0, 0.0, 9.8}};
  f.rear_imu = {true, {0.0, 0.0, 0.0}, {0.0, 0.0, 9.8}};
  f.rear_imu.sample_age_s = 0.004;
  aligner.Align(&f);
  f.body_imu.gyro_radps = {1.0, 0.0, 0.0};
  f.rear_imu.valid = false;
  aligner.Align(&f);  // the rear IMU is out: nothing to align to
  EXPECT_EQ(f.body_imu.gyro_radps.x(), 1.0);
  f.rear_imu.valid = true;
  f.body_imu.gyro_radps = {2.0, 0.0, 0.0};
  aligner.Align(&f);  // back: the body moves 4 of 5 ms back toward its 1.0
  EXPECT_NEAR(f.body_imu.gyro_radps.x(), 1.2, 1e-12);
  EXPECT_EQ(f.rear_imu.gyro_radps.x(), 0.0);
  // Ages beyond the frame are clamped to it.
  f.rear_imu.sample_age_s = 1.0;
  f.body_imu.sample_age_s = 0.0;
  f.body_imu.gyro_radps = {3.0, 0.0, 0.0};
  aligner.Align(&f);
  EXPECT_NEAR(f.body_imu.gyro_radps.x(), 2.0, 1e-12);
}

}  // namespace
}  // namespace rover::estimator
