#pragma once
// Where wheel rates go and sensor frames come from. The control loop sees only
// this interface: the built-in simulator (default) or real drivers over DDS
// (rt/rover/wheel_cmd out, rt/rover/sensors in; see app/src/dds_plant.hpp).
#include <memory>
#include <string>
#include <vector>

#include "rover/model/geometry.hpp"
#include "rover/sim/sensor_frame.hpp"
#include "rover/sim/simulator.hpp"

namespace rover::vehicle {

class Plant {
 public:
  virtual ~Plant() = default;
  /// Applies wheel rates [rad/s] for one control period of dt_s. enable = false
  /// asks the drivers to brake to zero.
  virtual void Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s) = 0;
  /// Moves the sensor frames that arrived since the last call into *frames
  /// (appended; the caller clears). Never blocks.
  virtual void TakeSensorFrames(std::vector<sim::SensorFrame>* frames) = 0;
  /// False with a reason when the plant cannot be trusted (no sensor data).
  [[nodiscard]] virtual bool Healthy(const char** why) const = 0;
  /// Ground truth when the plant knows it (the simulator), else nullptr.
  [[nodiscard]] virtual const sim::GroundTruth* Truth() const { return nullptr; }
  [[nodiscard]] virtual const char* Kind() const = 0;
  /// True when Apply only hands a setpoint over (no plant time passes), so the
  /// event-driven command path may call it between cycles (docs/CONTROL.md).
  [[nodiscard]] virtual bool TakesSetpointsBetweenCycles() const { return false; }
};

/// The built-in simulator as the plant: each control period is split into
/// substeps at the sensor rate, each producing one sensor frame.
class SimPlant final : public Plant {
 public:
  SimPlant(sim::SimOptions options, double loop_rate_hz, double sensor_rate_hz);
  void Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s) override;
  void TakeSensorFrames(std::vector<sim::SensorFrame>* frames) override;
  [[nodiscard]] bool Healthy(const char** why) const override;
  [[nodiscard]] const sim::GroundTruth* Truth() const override { return &sim_.Truth(); }
  [[nodiscard]] const char* Kind() const override { return "sim"; }
  [[nodiscard]] const sim::Simulator& simulator() const { return sim_; }

 private:
  sim::Simulator sim_;
  int substeps_;
  std::vector<sim::SensorFrame> pending_;
};

}  // namespace rover::vehicle
