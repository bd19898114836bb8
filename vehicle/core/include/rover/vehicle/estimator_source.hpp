#pragma once
// The passive-joint estimator (rover::estimator) as the vehicle's configuration source.
#include <memory>

#include "rover/estimator/estimator.hpp"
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
  return e;
}

class EstimatorSource final : public ConfigurationSource {
 public:
  explicit EstimatorSource(estimator::EstimatorOptions options) : estimator_(std::move(options)) {}
  void Update(const hw::SensorFrame& frame) override {
    estimate_ = ToConfigurationEstimate(estimator_.Update(frame));
  }
  [[nodiscard]] const ConfigurationEstimate& Estimate() const override { return estimate_; }
  void Rehearse(const hw::SensorFrame& frame) override {
    scratch_ = estimator_;  // fixed-size members only: a copy, no allocation
    scratch_.Update(frame);
  }

 private:
  estimator::Estimator estimator_;
  estimator::Estimator scratch_{estimator_};
  ConfigurationEstimate estimate_;
};

inline std::unique_ptr<ConfigurationSource> MakeEstimatorSource(const VehicleConfig& config) {
  estimator::EstimatorOptions options;
  options.geometry = config.geometry;
  options.use_joint_encoders = config.estimator_use_joint_encoders;
  options.gamma_common_sigma_mps = config.estimator_gamma_common_sigma_mps;
  options.gamma_level_time_constant_s = config.estimator_gamma_level_time_constant_s;
  return std::make_unique<EstimatorSource>(std::move(options));
}

}  // namespace rover::vehicle
