#pragma once
// The plant contract: where the vehicle's wheel rates go and its sensor frames come
// from. The control loop sees only this interface; the built-in simulator
// (rover/sim/sim_plant.hpp, loaded as a plant module) and real drivers over DDS
// (vehicle/app/src/dds_plant.hpp) are adapters of it (docs/VEHICLE.md, docs/DRIVERS.md).
// No DDS, no simulator, no allocation on the ok paths here.
#include <vector>

#include "rover/common/status.hpp"
#include "rover/hw/sensor_frame.hpp"
#include "rover/model/geometry.hpp"

namespace rover::hw {

/// Whether the plant can be trusted this cycle, and if not, why. `reason` points to
/// a string with static storage (a literal): a Health is copied into every cycle's
/// output and the diagnostics, so it must never own or allocate.
struct Health {
  bool ok = true;
  const char* reason = "";

  [[nodiscard]] static constexpr Health Ok() { return {}; }
  /// `reason` a literal, e.g. "plant: sensor frames stale (drivers silent)".
  [[nodiscard]] static constexpr Health Fault(const char* reason) { return {false, reason}; }
};

/// The lifecycle follows ros2_control's SystemInterface: the vehicle calls Configure
/// once (connect, allocate: no motion possible yet), Activate before its loop's first
/// cycle, Apply / TakeSensorFrames / CheckHealth while active, and Deactivate after the
/// last zero setpoint (the drivers brake and stop). Each returns a Status whose message
/// names the device; the vehicle refuses to start on a failed Configure or Activate.
class Plant {
 public:
  virtual ~Plant() = default;
  [[nodiscard]] virtual Status Configure() { return Status::Ok(); }
  [[nodiscard]] virtual Status Activate() { return Status::Ok(); }
  [[nodiscard]] virtual Status Deactivate() { return Status::Ok(); }
  /// Applies wheel rates [rad/s] for one control period of dt_s. enable = false
  /// asks the drivers to brake to zero. An error (the setpoint did not reach the
  /// drivers, a non-finite rate) makes the vehicle stop as for an unhealthy plant.
  [[nodiscard]] virtual Status Apply(const model::WheelRates& wheel_rates_radps, bool enable,
                                     double dt_s) = 0;
  /// Moves the sensor frames that arrived since the last call into *frames
  /// (appended; the caller clears). Never blocks.
  virtual void TakeSensorFrames(std::vector<SensorFrame>* frames) = 0;
  /// Not ok, with a reason, when the plant cannot be trusted (no sensor data): the
  /// vehicle then stops (fail safe).
  [[nodiscard]] virtual Health CheckHealth() const = 0;
  /// "sim", "dds": for logs and diagnostics (a static string).
  [[nodiscard]] virtual const char* Kind() const = 0;
  /// True when Apply only hands a setpoint over (no plant time passes), so the
  /// event-driven command path may call it between cycles (docs/CONTROL.md).
  [[nodiscard]] virtual bool TakesSetpointsBetweenCycles() const { return false; }
};

}  // namespace rover::hw
