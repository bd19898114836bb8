#pragma once
// The passive-joint estimator (rover::estimator), behind the IMU calibration, as the
// vehicle's configuration source.
#include <memory>

#include "rover/estimator/estimator.hpp"
#include "rover/estimator/vibration_canceller.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"

namespace rover::vehicle {

/// The vehicle's view of one estimator output (the fields its cycle and state use).
inline ConfigurationEstimate ToConfigurationEstimate(const estimator::EstimatorOutput& out) {
  ConfigurationEstimate e;
  e.config = out.configuration;
  e.front = out.front;
  e.rear = out.rear;
  e.valid = out.initialized;
  e.slip_mps = out.slip_mps;
  e.slipping = out.slipping;
  e.gamma_sigma_rad = out.gamma_sigma_rad;
  e.body_pitch_rad = out.body_pitch_rad;
  e.body_roll_rad = out.body_roll_rad;
  e.v_O_H_mps = out.v_inertial_H_mps;
  e.velocity_valid = out.initialized;
  e.inertial_restarts = out.inertial_restarts;
  return e;
}

/// The estimator behind the IMU calibration: every frame's IMU samples brought to one
/// instant, the start-up calibration first (no valid estimate while it runs: the vehicle
/// stands and says why), then every frame corrected (offsets, mountings) and the wheels'
/// vibration taken out before the estimator sees it.
class EstimatorSource final : public ConfigurationSource {
 public:
  EstimatorSource(const estimator::EstimatorOptions& options, const ImuConfig& imu)
      : estimator_(options),
        calibration_(imu.calibration),
        calibrator_(CalibratorOptions(imu, options.use_joint_encoders)),
        canceller_(CancellerOptions(imu)),
        calibrate_(imu.startup_calibration_s > 0.0) {}
  void Update(const hw::SensorFrame& frame) override {
    corrected_ = frame;
    aligner_.Align(&corrected_);
    if (calibrate_ && calibrator_.Add(corrected_, &calibration_) != estimator::ImuCalibrator::Phase::kReady) {
      estimate_.valid = false;
      estimate_.not_ready_reason = calibrator_.Reason();
      return;
    }
    estimator::CorrectFrame(calibration_, &corrected_);
    canceller_.Cancel(&corrected_);
    const Eigen::Vector3d w_B_radps = estimate_.w_B_radps;
    const bool body_rate_valid = estimate_.body_rate_valid;
    estimate_ = ToConfigurationEstimate(estimator_.Update(corrected_));
    const hw::ImuSample& body = corrected_.body_imu;
    estimate_.body_rate_valid = body_rate_valid || (body.valid && body.gyro_radps.allFinite());
    estimate_.w_B_radps = body.valid && body.gyro_radps.allFinite() ? body.gyro_radps : w_B_radps;
    estimate_.joint_zero = calibrator_.joint_zero();
  }
  [[nodiscard]] const ConfigurationEstimate& Estimate() const override { return estimate_; }
  void Rehearse(const hw::SensorFrame& frame) override {
    scratch_ = estimator_;  // fixed-size members only: a copy, no allocation
    hw::SensorFrame corrected = frame;
    estimator::ImuAligner aligner = aligner_;
    aligner.Align(&corrected);
    estimator::CorrectFrame(calibration_, &corrected);
    estimator::VibrationCanceller canceller = canceller_;
    canceller.Cancel(&corrected);
    scratch_.Update(corrected);
  }
  [[nodiscard]] const estimator::Estimator& estimator() const { return estimator_; }
  [[nodiscard]] const estimator::ImuCalibration& calibration() const { return calibration_; }
  [[nodiscard]] const estimator::ImuCalibrator& calibrator() const { return calibrator_; }

 private:
  static estimator::ImuCalibratorOptions CalibratorOptions(const ImuConfig& imu, bool joint_encoders) {
    estimator::ImuCalibratorOptions o;
    o.startup_s = imu.startup_calibration_s;
    o.joint_zero_max_rad = imu.startup_joint_zero_max_rad;
    o.joint_encoders = joint_encoders;
    return o;
  }
  static estimator::VibrationCancellerOptions CancellerOptions(const ImuConfig& imu) {
    estimator::VibrationCancellerOptions o;
    o.cycles_per_rev = imu.vibration_cycles_per_rev;
    return o;
  }

  estimator::Estimator estimator_;
  estimator::Estimator scratch_{estimator_};
  estimator::ImuAligner aligner_;
  estimator::ImuCalibration calibration_;
  estimator::ImuCalibrator calibrator_;
  estimator::VibrationCanceller canceller_;
  bool calibrate_;
  hw::SensorFrame corrected_;
  ConfigurationEstimate estimate_;
};

/// The estimator's options from the vehicle's settings: the one place that maps them.
inline estimator::EstimatorOptions EstimatorOptionsFor(const VehicleConfig& config) {
  estimator::EstimatorOptions options;
  options.geometry = config.geometry;
  options.use_joint_encoders = config.estimator_use_joint_encoders;
  options.gamma_common_sigma_mps = config.estimator_gamma_common_sigma_mps;
  options.gamma_level_time_constant_s = config.estimator_gamma_level_time_constant_s;
  return options;
}

inline std::unique_ptr<EstimatorSource> MakeEstimatorSource(const VehicleConfig& config) {
  return std::make_unique<EstimatorSource>(EstimatorOptionsFor(config), config.imu);
}

}  // namespace rover::vehicle
