#pragma once
// The passive-joint estimator (rover::estimator) as the vehicle's configuration source.
#include <memory>

#include "rover/estimator/estimator.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"

namespace rover::vehicle {

class EstimatorSource final : public ConfigurationSource {
 public:
  explicit EstimatorSource(estimator::EstimatorOptions options) : estimator_(std::move(options)) {}
  void Update(const hw::SensorFrame& frame) override {
    const auto& out = estimator_.Update(frame);
    estimate_.config = out.configuration;
    estimate_.front = out.front;
    estimate_.rear = out.rear;
    estimate_.valid = out.initialized;
    estimate_.slip_mps = out.slip_mps;
    estimate_.slipping = out.slipping;
    estimate_.gamma_sigma_rad = out.gamma_sigma_rad;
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
