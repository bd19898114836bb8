// The wheels' vibration taken out of the IMU samples (rover/estimator/vibration_canceller.hpp):
// on synthetic samples with a known vibration, and on the simulator's out-of-the-box IMUs.
#include "rover/estimator/vibration_canceller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "flat_ground.hpp"
#include "rover/estimator/imu_calibration.hpp"
#include "rover/model/model.hpp"
#include "rover/sim/simulator.hpp"

namespace rover::estimator {
namespace {

using testing::kDt;

constexpr double kCyclesPerRev = 48.0;

// Samples of three IMUs on a rover rolling at `wheel_rate_radps`: gravity, a slow tilt
// motion (0.7 Hz, 0.2 m/s^2 and 0.02 rad/s), white noise and, when `vibrate`, each IMU's
// own vibration at 48 cycles per revolution of its pod's wheels (amplitude per rad/s
// and phase differ per IMU and axis).
class SyntheticRover {
 public:
  explicit SyntheticRover(double wheel_rate_radps) : rate_radps_(wheel_rate_radps) {}

  hw::SensorFrame Next(bool vibrate) {
    t_s_ += kDt;
    angle_rad_ += rate_radps_ * kDt;
    hw::SensorFrame f;
    f.dt_s = kDt;
    f.stamp_s = t_s_;
    f.wheels.valid = true;
    f.wheels.angle_rad.fill(angle_rad_);
    f.wheels.rate_radps.fill(rate_radps_);
    hw::ImuSample* imus[3] = {&f.body_imu, &f.front_imu, &f.rear_imu};
    const double slow = std::sin(2.0 * M_PI * 0.7 * t_s_);
    for (int k = 0; k < 3; ++k) {
      hw::ImuSample& s = *imus[k];
      s.valid = true;
      s.accel_mps2 = Eigen::Vector3d(0.2 * slow, -0.1 * slow, 9.81);
      s.gyro_radps = Eigen::Vector3d(0.02 * slow, 0.01 * slow, 0.0);
      nominal_accel_[k] = s.accel_mps2;
      nominal_gyro_[k] = s.gyro_radps;
      for (int i = 0; i < 3; ++i) {
        s.accel_mps2(i) += 0.02 * n01_(rng_);
        s.gyro_radps(i) += 2e-3 * n01_(rng_);
        if (!vibrate) continue;
        const double phase = kCyclesPerRev * angle_rad_ + 0.7 * k + 1.3 * i;
        s.accel_mps2(i) += AccelAmplitude(k, i) * std::abs(rate_radps_) * std::sin(phase);
        s.gyro_radps(i) += 0.01 * std::abs(rate_radps_) * std::cos(phase);
      }
    }
    return f;
  }
  // [m/s^2 per rad/s]: the simulator's split (z, half of it in x, little in y).
  static double AccelAmplitude(int k, int i) {
    return (i == 2 ? 0.15 : i == 0 ? 0.075 : 0.01) * (1.0 + 0.1 * k);
  }
  [[nodiscard]] const Eigen::Vector3d& nominal_accel(std::size_t k) const { return nominal_accel_[k]; }

 private:
  double rate_radps_;
  double t_s_ = 0.0;
  double angle_rad_ = 0.0;
  std::array<Eigen::Vector3d, 3> nominal_accel_{};
  std::array<Eigen::Vector3d, 3> nominal_gyro_{};
  std::mt19937 rng_{7};
  std::normal_distribution<double> n01_{0.0, 1.0};
};

const hw::ImuSample& Imu(const hw::SensorFrame& f, std::size_t k) {
  return k == 0 ? f.body_imu : (k == 1 ? f.front_imu : f.rear_imu);
}

// After 3 s of rolling the canceller knows each IMU's vibration to a few per cent
// and leaves of it less than a twentieth, while the slow motion passes: the cleaned samples
// are as close to the motion as samples that never vibrated.
TEST(estimator_VibrationCanceller, TakesOutTheWheelsVibrationAndPassesTheMotion) {
  VibrationCanceller canceller;
  SyntheticRover rover(1.5);
  for (int n = 0; n < 600; ++n) {  // 3 s
    hw::SensorFrame f = rover.Next(true);
    canceller.Cancel(&f);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(canceller.AccelAmplitude(k)(i), SyntheticRover::AccelAmplitude(static_cast<int>(k), i),
                  0.01)
          << "imu " << k << " axis " << i;
      EXPECT_NEAR(canceller.GyroAmplitude(k)(i), 0.01, 1e-3) << "imu " << k << " axis " << i;
    }
  }
  double cleaned_sq = 0.0;
  double vibrating_sq = 0.0;
  int n_samples = 0;
  SyntheticRover quiet(1.5);  // the same motion and noise, never vibrating
  for (int n = 0; n < 600; ++n) (void)quiet.Next(false);
  for (int n = 0; n < 600; ++n) {
    hw::SensorFrame f = rover.Next(true);
    const hw::SensorFrame q = quiet.Next(false);
    const double raw_z = f.body_imu.accel_mps2.z() - q.body_imu.accel_mps2.z();
    canceller.Cancel(&f);
    for (std::size_t k = 0; k < 3; ++k) {
      cleaned_sq += (Imu(f, k).accel_mps2 - Imu(q, k).accel_mps2).squaredNorm();
      ++n_samples;
    }
    vibrating_sq += raw_z * raw_z;
  }
  const double cleaned_rms = std::sqrt(cleaned_sq / n_samples);
  const double vibration_rms = std::sqrt(vibrating_sq / 600);
  EXPECT_NEAR(vibration_rms, 0.15 * 1.5 / std::sqrt(2.0), 0.01);
  EXPECT_LT(cleaned_rms, 0.05 * vibration_rms) << "cleaned " << cleaned_rms << " vibration " << vibration_rms;
}

// A riser's impact (a sample of 3 g) teaches the canceller nothing; standing still, with
// the encoders lost or with the canceller off, the samples pass as they are.
TEST(estimator_VibrationCanceller, AnImpactTeachesNothingAndWithoutWheelsNothingChanges) {
  VibrationCanceller canceller;
  SyntheticRover rover(1.5);
  for (int n = 0; n < 600; ++n) {
    hw::SensorFrame f = rover.Next(true);
    canceller.Cancel(&f);
  }
  const Eigen::Vector3d learned = canceller.AccelAmplitude(1);
  hw::SensorFrame impact = rover.Next(true);
  impact.front_imu.accel_mps2.x() += 30.0;
  canceller.Cancel(&impact);
  EXPECT_LT((canceller.AccelAmplitude(1) - learned).norm(), 1e-3);

  SyntheticRover parked(0.0);
  VibrationCanceller fresh;
  hw::SensorFrame still = parked.Next(false);
  const hw::SensorFrame as_read = still;
  fresh.Cancel(&still);
  EXPECT_EQ(still.front_imu.accel_mps2, as_read.front_imu.accel_mps2);
  hw::SensorFrame no_encoders = rover.Next(true);
  no_encoders.wheels.valid = false;
  const hw::SensorFrame before = no_encoders;
  canceller.Cancel(&no_encoders);
  EXPECT_EQ(no_encoders.rear_imu.accel_mps2, before.rear_imu.accel_mps2);
  VibrationCancellerOptions off_options;
  off_options.cycles_per_rev = 0.0;
  VibrationCanceller off(off_options);
  hw::SensorFrame rolling = rover.Next(true);
  const hw::SensorFrame unchanged = rolling;
  off.Cancel(&rolling);
  EXPECT_EQ(rolling.body_imu.gyro_radps, unchanged.body_imu.gyro_radps);
}

// On the simulator's out-of-the-box IMUs rolling at 0.3 m/s on level ground (each
// frame corrected with the true offsets), the canceller finds the vibration the
// simulator's model puts on every pod: 0.15 m/s^2 per rad/s up, half of it forward.
TEST(estimator_VibrationCanceller, FindsTheSimulatorsVibration) {
  sim::SimOptions options = testing::Flat(3);
  sim::Simulator sim(options);
  ImuCalibration truth_offsets;
  for (std::size_t k = 0; k < 3; ++k) {
    truth_offsets.gyro_bias_I_radps[k] = sim.Imu(k).GyroBias();
    truth_offsets.accel_bias_I_mps2[k] = sim.Imu(k).AccelBias();
  }
  ImuAligner aligner;
  VibrationCanceller canceller;
  const model::WheelRates rates = model::PlanarFlatWheelRates(options.geometry, 0.3, 0.0, 0.0, 0.0);
  for (int n = 0; n < 800; ++n) {  // 4 s
    ASSERT_EQ(sim.Step(rates, kDt), sim::StepStatus::kOk);
    hw::SensorFrame f = sim.LatestSensors();
    aligner.Align(&f);
    CorrectFrame(truth_offsets, &f);
    canceller.Cancel(&f);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = canceller.AccelAmplitude(k);
    EXPECT_NEAR(a.z(), 0.15, 0.015) << "imu " << k;
    EXPECT_NEAR(a.x(), 0.075, 0.015) << "imu " << k;
    EXPECT_LT(a.y(), 0.01) << "imu " << k;
  }
}

}  // namespace
}  // namespace rover::estimator
