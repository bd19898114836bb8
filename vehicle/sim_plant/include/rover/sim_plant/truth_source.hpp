#pragma once
// The simulator's truth as the vehicle's configuration source: for tests and
// `--estimator truth` with the in-process simulator. The vehicle itself never sees the
// truth otherwise.
#include "rover/sim/simulator.hpp"
#include "rover/vehicle/cycle.hpp"

namespace rover::sim_plant {

class TruthConfigurationSource final : public vehicle::ConfigurationSource {
 public:
  /// `truth` is the simulator's, read on the loop thread that steps it.
  explicit TruthConfigurationSource(const sim::GroundTruth* truth) : truth_(truth) {}
  void Update(const hw::SensorFrame& frame) override;
  [[nodiscard]] const vehicle::ConfigurationEstimate& Estimate() const override { return estimate_; }

 private:
  const sim::GroundTruth* truth_;
  vehicle::ConfigurationEstimate estimate_;
};

}  // namespace rover::sim_plant
