// The frame gate (rover/vehicle/frame_gate.hpp): what a driver's frame must satisfy
// before it reaches the estimator, and the dt it gets.
#include "rover/vehicle/frame_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rover::vehicle {
namespace {

constexpr double kPeriodS = 0.005;
constexpr double kT0S = 1766393621.0;  // an epoch-scale stamp, as drivers send

hw::SensorFrame Frame(uint64_t seq, double stamp_s) {
  hw::SensorFrame f;
  f.seq = seq;
  f.stamp_s = stamp_s;
  for (auto* imu : {&f.body_imu, &f.front_imu, &f.rear_imu}) {
    imu->valid = true;
    imu->accel_mps2 = {0.0, 0.0, 9.81};
  }
  f.wheels.valid = true;
  return f;
}

TEST(FrameGate, RegularFramesGetTheirStampDifferenceAsDt) {
  FrameGate gate;
  for (uint64_t k = 1; k <= 10; ++k) {
    hw::SensorFrame f = Frame(k, kT0S + static_cast<double>(k) * kPeriodS + (k % 2 ? 1e-4 : -1e-4));
    ASSERT_EQ(gate.Admit(&f), FrameVerdict::kAccepted);
    if (k == 1) {
      EXPECT_EQ(f.dt_s, 0.0);
      EXPECT_FALSE(f.continuous) << "nothing before the first frame";
    } else {
      EXPECT_NEAR(f.dt_s, kPeriodS + (k % 2 ? 2e-4 : -2e-4), 1e-6);
      EXPECT_TRUE(f.continuous);
    }
  }
  EXPECT_EQ(gate.counters().accepted, 10u);
  EXPECT_EQ(gate.counters().missed, 0u);
  EXPECT_EQ(gate.counters().stream_first_seq, 1u);
}

TEST(FrameGate, NonFiniteValuesInAValidDeviceAreRejected) {
  FrameGate gate;
  hw::SensorFrame first = Frame(1, kT0S);
  ASSERT_EQ(gate.Admit(&first), FrameVerdict::kAccepted);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  hw::SensorFrame imu = Frame(2, kT0S + kPeriodS);
  imu.front_imu.gyro_radps.y() = nan;
  EXPECT_EQ(gate.Admit(&imu), FrameVerdict::kNonFinite);
  hw::SensorFrame wheel = Frame(3, kT0S + 2 * kPeriodS);
  wheel.wheels.rate_radps[4] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(gate.Admit(&wheel), FrameVerdict::kNonFinite);
  hw::SensorFrame joint = Frame(4, kT0S + 3 * kPeriodS);
  joint.rear_joints = {true, nan, 0.0};
  EXPECT_EQ(gate.Admit(&joint), FrameVerdict::kNonFinite);
  hw::SensorFrame stamp = Frame(5, nan);
  EXPECT_EQ(gate.Admit(&stamp), FrameVerdict::kNonFinite);
  hw::SensorFrame age = Frame(5, kT0S + 4 * kPeriodS);
  age.rear_imu.sample_age_s = nan;
  EXPECT_EQ(gate.Admit(&age), FrameVerdict::kNonFinite);
  EXPECT_EQ(gate.counters().rejected_nonfinite, 5u);
  // A device marked invalid may carry anything: the estimator never reads it.
  hw::SensorFrame invalid = Frame(6, kT0S + 5 * kPeriodS);
  invalid.rear_imu = {false, {nan, nan, nan}, {nan, nan, nan}};
  invalid.wheels.valid = false;
  invalid.wheels.angle_rad[0] = nan;
  EXPECT_EQ(gate.Admit(&invalid), FrameVerdict::kAccepted);
  // The rejected frames count as missed: their dt spans them.
  EXPECT_NEAR(invalid.dt_s, 5 * kPeriodS, 1e-6);
  EXPECT_EQ(gate.counters().missed, 4u);
}

TEST(FrameGate, DuplicatesAndLateFramesAreRejected) {
  FrameGate gate;
  for (uint64_t k : {1, 2, 4}) {
    hw::SensorFrame f = Frame(k, kT0S + static_cast<double>(k) * kPeriodS);
    ASSERT_EQ(gate.Admit(&f), FrameVerdict::kAccepted);
  }
  hw::SensorFrame duplicate = Frame(4, kT0S + 4 * kPeriodS);
  EXPECT_EQ(gate.Admit(&duplicate), FrameVerdict::kOldSeq);
  hw::SensorFrame late = Frame(3, kT0S + 3 * kPeriodS);  // reordered: arrives after 4
  EXPECT_EQ(gate.Admit(&late), FrameVerdict::kOldSeq);
  hw::SensorFrame next = Frame(5, kT0S + 5 * kPeriodS);
  ASSERT_EQ(gate.Admit(&next), FrameVerdict::kAccepted);
  EXPECT_NEAR(next.dt_s, kPeriodS, 1e-6);
  EXPECT_EQ(gate.counters().rejected_old_seq, 2u);
  EXPECT_EQ(gate.counters().missed, 1u);  // seq 3 never made it in time
}

TEST(FrameGate, AClockStepGetsTheSeqGapTimesTheNominalPeriod) {
  FrameGate gate;
  hw::SensorFrame a = Frame(1, kT0S);
  ASSERT_EQ(gate.Admit(&a), FrameVerdict::kAccepted);
  hw::SensorFrame back = Frame(2, kT0S - 3.0);  // the drivers' clock stepped back 3 s
  ASSERT_EQ(gate.Admit(&back), FrameVerdict::kAccepted);
  EXPECT_NEAR(back.dt_s, kPeriodS, 1e-12);
  EXPECT_FALSE(back.continuous) << "a stand-in dt: the step may as well have been a stall";
  hw::SensorFrame after = Frame(3, kT0S - 3.0 + kPeriodS);  // and runs on from there
  ASSERT_EQ(gate.Admit(&after), FrameVerdict::kAccepted);
  EXPECT_NEAR(after.dt_s, kPeriodS, 1e-6);
  EXPECT_TRUE(after.continuous);
  hw::SensorFrame forward = Frame(4, kT0S + 100.0);  // and forward 103 s
  ASSERT_EQ(gate.Admit(&forward), FrameVerdict::kAccepted);
  EXPECT_NEAR(forward.dt_s, kPeriodS, 1e-12);
  EXPECT_EQ(gate.counters().clock_steps, 2u);
}

TEST(FrameGate, ADriverThatSampledLateKeepsItsStampsDt) {
  // The driver's thread was preempted: the next sample, seq + 1, came 30 ms later. Its
  // stamp says so; it is no clock step.
  FrameGate gate;
  hw::SensorFrame a = Frame(1, kT0S);
  ASSERT_EQ(gate.Admit(&a), FrameVerdict::kAccepted);
  hw::SensorFrame late = Frame(2, kT0S + 0.030);
  ASSERT_EQ(gate.Admit(&late), FrameVerdict::kAccepted);
  EXPECT_NEAR(late.dt_s, 0.030, 1e-6);
  EXPECT_TRUE(late.continuous);
  EXPECT_EQ(gate.counters().clock_steps, 0u);
  // Beyond max_sample_gap_s it is a clock step.
  hw::SensorFrame jumped = Frame(3, kT0S + 0.030 + 0.5);
  ASSERT_EQ(gate.Admit(&jumped), FrameVerdict::kAccepted);
  EXPECT_NEAR(jumped.dt_s, kPeriodS, 1e-12);
  EXPECT_FALSE(jumped.continuous);
  EXPECT_EQ(gate.counters().clock_steps, 1u);
}

TEST(FrameGate, AfterAStallTheDtIsBounded) {
  FrameGate gate;
  hw::SensorFrame a = Frame(1, kT0S);
  ASSERT_EQ(gate.Admit(&a), FrameVerdict::kAccepted);
  hw::SensorFrame b = Frame(201, kT0S + 1.0);  // 1 s of frames lost
  ASSERT_EQ(gate.Admit(&b), FrameVerdict::kAccepted);
  EXPECT_EQ(b.dt_s, FrameGateOptions{}.max_dt_s);
  EXPECT_FALSE(b.continuous) << "the estimator cannot integrate over the second lost";
  EXPECT_EQ(gate.counters().missed, 199u);
  EXPECT_EQ(gate.counters().gaps_clamped, 1u);
  EXPECT_EQ(gate.counters().clock_steps, 0u);
}

TEST(FrameGate, ARestartedDriverIsTakenAnewAfterARunOfFrames) {
  FrameGate gate;
  for (uint64_t k = 1; k <= 500; ++k) {
    hw::SensorFrame f = Frame(k, kT0S + static_cast<double>(k) * kPeriodS);
    ASSERT_EQ(gate.Admit(&f), FrameVerdict::kAccepted);
  }
  // The driver restarts and counts from 1 again.
  const int run = FrameGateOptions{}.restart_after;
  for (int k = 1; k <= run + 5; ++k) {
    hw::SensorFrame f = Frame(static_cast<uint64_t>(k), kT0S + 3.0 + k * kPeriodS);
    const FrameVerdict v = gate.Admit(&f);
    if (k < run) {
      EXPECT_EQ(v, FrameVerdict::kOldSeq) << k;
    } else {
      EXPECT_EQ(v, FrameVerdict::kAccepted) << k;
      EXPECT_EQ(f.dt_s, k == run ? 0.0 : f.dt_s);
      EXPECT_EQ(f.continuous, k != run) << "the new stream starts without a past";
    }
  }
  EXPECT_EQ(gate.counters().restarts, 1u);
  EXPECT_EQ(gate.counters().rejected_old_seq, static_cast<uint64_t>(run - 1));
  EXPECT_EQ(gate.counters().stream_first_seq, static_cast<uint64_t>(run)) << "the new stream's first frame";
}

// A driver's IMU stream as rover-sim's: each sample is its period's mean and the running
// integrals sum them. Frame 4 carries an impact (a large acceleration for one period).
struct ImuStream {
  Eigen::Vector3d gyro_integral = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_integral = Eigen::Vector3d::Zero();
  hw::SensorFrame Next(uint64_t seq) {
    hw::SensorFrame f = Frame(seq, kT0S + static_cast<double>(seq) * kPeriodS);
    const Eigen::Vector3d gyro{0.0, 0.01 * static_cast<double>(seq), 0.0};
    const Eigen::Vector3d accel{seq == 4 ? 60.0 : 0.1 * static_cast<double>(seq), 0.0, 9.81};
    gyro_integral += kPeriodS * gyro;
    accel_integral += kPeriodS * accel;
    for (auto* imu : {&f.body_imu, &f.front_imu, &f.rear_imu}) {
      imu->gyro_radps = gyro;
      imu->accel_mps2 = accel;
      imu->integrals_valid = true;
      imu->gyro_integral_rad = gyro_integral;
      imu->accel_integral_mps = accel_integral;
    }
    return f;
  }
};

TEST(FrameGate, AfterLostFramesTheImuRatesAreTheMeanOverTheGapFromTheIntegrals) {
  FrameGate gate;
  ImuStream stream;
  for (uint64_t k = 1; k <= 3; ++k) {
    hw::SensorFrame f = stream.Next(k);
    ASSERT_EQ(gate.Admit(&f), FrameVerdict::kAccepted);
    EXPECT_EQ(f.body_imu.accel_mps2.x(), 0.1 * static_cast<double>(k)) << "no gap: the sample as sent";
  }
  (void)stream.Next(4);  // lost on the way, with the impact
  hw::SensorFrame f5 = stream.Next(5);
  ASSERT_EQ(gate.Admit(&f5), FrameVerdict::kAccepted);
  EXPECT_NEAR(f5.dt_s, 2.0 * kPeriodS, 1e-6);
  EXPECT_TRUE(f5.continuous) << "a bridged gap is integrated over";
  // The velocity increment over the gap is the impact's plus frame 5's: the estimator's
  // accel * dt gets exactly that, not frame 5's sample over two periods.
  for (const auto* imu : {&f5.body_imu, &f5.front_imu, &f5.rear_imu}) {
    EXPECT_NEAR(imu->accel_mps2.x() * f5.dt_s, kPeriodS * (60.0 + 0.5), 1e-6);
    // dt from epoch-scale stamps resolves ~0.24 us: the mean is good to ~1e-4 relative.
    EXPECT_NEAR(imu->accel_mps2.z(), 9.81, 1e-3);
    EXPECT_NEAR(imu->gyro_radps.y() * f5.dt_s, kPeriodS * (0.04 + 0.05), 1e-9);
  }
  EXPECT_EQ(gate.counters().gaps_bridged, 1u);
  EXPECT_EQ(gate.counters().missed, 1u);
}

TEST(FrameGate, WithoutIntegralsOrAfterADropoutTheSampleAfterAGapIsKept) {
  ImuStream stream;
  FrameGate without;
  FrameGate dropout;
  for (uint64_t k = 1; k <= 3; ++k) {
    hw::SensorFrame f = stream.Next(k);
    hw::SensorFrame plain = f;
    for (auto* imu : {&plain.body_imu, &plain.front_imu, &plain.rear_imu}) imu->integrals_valid = false;
    if (k == 3) {
      // The body IMU dropped out in the last frame before the gap: nothing to difference.
      f.body_imu.valid = false;
      f.body_imu.integrals_valid = false;
    }
    ASSERT_EQ(without.Admit(&plain), FrameVerdict::kAccepted);
    ASSERT_EQ(dropout.Admit(&f), FrameVerdict::kAccepted);
  }
  (void)stream.Next(4);
  hw::SensorFrame f5 = stream.Next(5);
  hw::SensorFrame plain5 = f5;
  for (auto* imu : {&plain5.body_imu, &plain5.front_imu, &plain5.rear_imu}) imu->integrals_valid = false;
  ASSERT_EQ(without.Admit(&plain5), FrameVerdict::kAccepted);
  ASSERT_EQ(dropout.Admit(&f5), FrameVerdict::kAccepted);
  EXPECT_EQ(plain5.body_imu.accel_mps2.x(), 0.5);
  EXPECT_EQ(without.counters().gaps_bridged, 0u);
  EXPECT_EQ(f5.body_imu.accel_mps2.x(), 0.5) << "the body IMU has no integrals before the gap";
  EXPECT_NEAR(f5.front_imu.accel_mps2.x() * f5.dt_s, kPeriodS * 60.5, 1e-6) << "the pods' still do";
  EXPECT_EQ(dropout.counters().gaps_bridged, 1u);
}

TEST(FrameGate, IntegralsThatGiveAnImpossibleMeanOverTheGapAreIgnored) {
  FrameGate gate;
  ImuStream stream;
  hw::SensorFrame f1 = stream.Next(1);
  ASSERT_EQ(gate.Admit(&f1), FrameVerdict::kAccepted);
  (void)stream.Next(2);  // lost on the way
  hw::SensorFrame f3 = stream.Next(3);
  // A driver that reset its sums without restarting its seq: -1 km/s over 5 ms.
  f3.body_imu.accel_integral_mps.x() -= 1000.0;
  ASSERT_EQ(gate.Admit(&f3), FrameVerdict::kAccepted);
  EXPECT_DOUBLE_EQ(f3.body_imu.accel_mps2.x(), 0.3) << "the sample as sent";
  EXPECT_NEAR(f3.front_imu.accel_mps2.x() * f3.dt_s, kPeriodS * (0.2 + 0.3), 1e-6) << "the pods' are sums";
  EXPECT_TRUE(f3.body_imu.accel_mps2.allFinite());
}

}  // namespace
}  // namespace rover::vehicle
