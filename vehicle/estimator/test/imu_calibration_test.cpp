// The at-rest IMU calibration and the frame correction (rover/estimator/imu_calibration.hpp)
// on the simulator's out-of-the-box IMUs.
#include "rover/estimator/imu_calibration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <string>

#include "rover/common/units.hpp"
#include "flat_ground.hpp"
#include "rover/model/screws.hpp"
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

// A frame at rest: the body's accelerometer reads g straight up, each end pod's the body's
// reading turned by `tilt_P[j]` (what the joints' angles and the pods' offset changes
// make of it), the gyros nothing.
hw::SensorFrame RestFrame(const std::array<Eigen::Matrix3d, 3>& tilt_P, double alpha_rad = 0.0,
                          double beta_rad = 0.0) {
  hw::SensorFrame f;
  f.dt_s = kDt;
  f.wheels.valid = true;
  const Eigen::Vector3d up_B(0.0, 0.0, 9.81);
  hw::ImuSample* imus[3] = {&f.body_imu, &f.front_imu, &f.rear_imu};
  for (std::size_t k = 0; k < 3; ++k) {
    imus[k]->valid = true;
    imus[k]->accel_mps2 = tilt_P[k] * up_B;
  }
  f.front_joints = {true, alpha_rad, beta_rad};
  f.rear_joints = {true, 0.0, 0.0};
  return f;
}

Eigen::Matrix3d Turn(double rx_rad, double ry_rad) {
  return (Eigen::AngleAxisd(rx_rad, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(ry_rad, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// The angle between two readings [rad].
double Between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Calibrates at rest on `frame` and returns the calibrator (the offsets in `cal`).
ImuCalibrator CalibrateAtRest(const hw::SensorFrame& frame, ImuCalibratorOptions options,
                              ImuCalibration* cal) {
  ImuCalibrator calibrator(options);
  for (int k = 0; k < 1000 && calibrator.Add(frame, cal) != ImuCalibrator::Phase::kReady; ++k) {
  }
  EXPECT_EQ(calibrator.phase(), ImuCalibrator::Phase::kReady);
  return calibrator;
}

// The calibrator with the joints' zero at the vehicle's default limit (1.5 deg).
ImuCalibratorOptions JointZeroOptions() {
  ImuCalibratorOptions options;
  options.joint_zero_max_rad = 1.5 * kDegToRad;
  return options;
}

// On one plane the joints are straight: a pod accelerometer that reads 0.6 deg off the
// body's (its offsets changed since the file) is aligned with the body's, the reading's
// magnitude kept; the body's offsets are untouched.
TEST(estimator_ImuCalibrator, OnOnePlaneThePodsAccelerometersAreAlignedWithTheBodys) {
  const hw::SensorFrame f =
      RestFrame({Eigen::Matrix3d::Identity(), Turn(0.0, 0.6 * kDegToRad), Turn(-0.4 * kDegToRad, 0.0)});
  ImuCalibration cal;
  const ImuCalibrator calibrator = CalibrateAtRest(f, JointZeroOptions(), &cal);
  EXPECT_EQ(calibrator.joint_zero().result, JointZero::Result::kZeroed);
  EXPECT_NEAR(calibrator.joint_zero().largest_tilt_rad, 0.6 * kDegToRad, 1e-9);
  hw::SensorFrame corrected = f;
  CorrectFrame(cal, &corrected);
  EXPECT_LT(Between(corrected.front_imu.accel_mps2, corrected.body_imu.accel_mps2), 1e-9);
  EXPECT_LT(Between(corrected.rear_imu.accel_mps2, corrected.body_imu.accel_mps2), 1e-9);
  EXPECT_NEAR(corrected.front_imu.accel_mps2.norm(), 9.81, 1e-9);
  EXPECT_EQ(cal.accel_bias_I_mps2[0], Eigen::Vector3d::Zero());
  // Off, nothing changes.
  ImuCalibration untouched;
  EXPECT_EQ(CalibrateAtRest(f, ImuCalibratorOptions{}, &untouched).joint_zero().result,
            JointZero::Result::kNotYet);
  EXPECT_EQ(untouched.accel_bias_I_mps2[1], Eigen::Vector3d::Zero());
}

// A pod tilted 4 deg against the body at rest is a rover not on one plane (a pod on a
// slope): neither pod's offsets change, and the calibrator says what it found.
TEST(estimator_ImuCalibrator, APodTiltedBeyondTheLimitIsARoverNotOnOnePlane) {
  const hw::SensorFrame f =
      RestFrame({Eigen::Matrix3d::Identity(), Turn(0.0, 4.0 * kDegToRad), Turn(0.3 * kDegToRad, 0.0)});
  ImuCalibration cal;
  const ImuCalibrator calibrator = CalibrateAtRest(f, JointZeroOptions(), &cal);
  EXPECT_EQ(calibrator.joint_zero().result, JointZero::Result::kNotOnOnePlane);
  EXPECT_NEAR(calibrator.joint_zero().largest_tilt_rad, 4.0 * kDegToRad, 1e-9);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(cal.accel_bias_I_mps2[k], Eigen::Vector3d::Zero());
}

// With joint encoders the joints are as they read: a front pod pitched 5 deg by its
// joint and 0.5 deg off by its offsets is aligned with the body's gravity turned by the
// joint, not with the body's reading.
TEST(estimator_ImuCalibrator, WithJointEncodersTheJointsAreAsTheyRead) {
  const double alpha_rad = 5.0 * kDegToRad;
  const Eigen::Matrix3d R_BP = model::PodRotation({alpha_rad, 0.0, 0.0});
  const hw::SensorFrame f =
      RestFrame({Eigen::Matrix3d::Identity(), Turn(0.5 * kDegToRad, 0.0) * R_BP.transpose(),
                 Eigen::Matrix3d::Identity()},
                alpha_rad);
  ImuCalibratorOptions options = JointZeroOptions();
  options.joint_encoders = true;
  ImuCalibration cal;
  const ImuCalibrator calibrator = CalibrateAtRest(f, options, &cal);
  EXPECT_EQ(calibrator.joint_zero().result, JointZero::Result::kZeroed);
  const Eigen::Vector3d expected_P = R_BP.transpose() * f.body_imu.accel_mps2;
  EXPECT_NEAR(calibrator.joint_zero().largest_tilt_rad, Between(f.front_imu.accel_mps2, expected_P), 1e-9);
  EXPECT_GT(calibrator.joint_zero().largest_tilt_rad, 0.49 * kDegToRad);
  hw::SensorFrame corrected = f;
  CorrectFrame(cal, &corrected);
  EXPECT_LT(Between(corrected.front_imu.accel_mps2, expected_P), 1e-9);
  // Without the encoders the same pod is 5 deg off the body's: not on one plane.
  options.joint_encoders = false;
  ImuCalibration without;
  EXPECT_EQ(CalibrateAtRest(f, options, &without).joint_zero().result, JointZero::Result::kNotOnOnePlane);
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
