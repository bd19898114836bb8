#pragma once
// The built-in simulator as an adapter of the plant contract (rover/hw/plant.hpp):
// each control period is split into substeps at the sensor rate, each producing one
// sensor frame. Always healthy; its ground truth is there for tests, the vehicle's
// `--estimator truth` and the published pose.
#include <vector>

#include "rover/hw/plant.hpp"
#include "rover/sim/simulator.hpp"

namespace rover::sim {

class SimPlant final : public hw::Plant {
 public:
  SimPlant(SimOptions options, double loop_rate_hz, double sensor_rate_hz);
  void Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s) override;
  void TakeSensorFrames(std::vector<hw::SensorFrame>* frames) override;
  [[nodiscard]] hw::Health CheckHealth() const override { return hw::Health::Ok(); }
  [[nodiscard]] const char* Kind() const override { return "sim"; }
  [[nodiscard]] const GroundTruth* Truth() const { return &sim_.Truth(); }
  [[nodiscard]] const Simulator& simulator() const { return sim_; }

 private:
  Simulator sim_;
  int substeps_;
  std::vector<hw::SensorFrame> pending_;
};

}  // namespace rover::sim
