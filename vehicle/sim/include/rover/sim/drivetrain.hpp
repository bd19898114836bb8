#pragma once
// The motors between a wheel setpoint and the simulator (rover-sim, docs/SIM.md): what
// a real drive does to a setpoint before the wheels turn. Per wheel a first-order lag
// (the speed loop's closed-loop response), then the drive's own acceleration limit
// (above the vehicle's 12 rad/s^2 wheel-command limit, so a well-behaved setpoint
// stream is followed and only steps show it), then the rate limit. enable = false
// brakes every wheel to zero at the acceleration limit, whatever the setpoint says.
// The simulator is then stepped with these actual rates, so its encoders measure them.
// Pure: no clock, no allocation, deterministic.
#include "rover/model/geometry.hpp"

namespace rover::sim {

struct DrivetrainOptions {
  /// First-order lag of each motor's speed loop (0 = none): a ~30 Hz speed loop. The
  /// vehicle does not compensate the lag.
  double time_constant_s = 0.005;
  double accel_limit_radps2 = 20.0;  ///< the motors' own |d rate / dt| limit (> 0)
  double rate_limit_radps = 8.0;     ///< |rate| limit (the geometry's wheel_rate_limit_radps)
};

class Drivetrain {
 public:
  /// Precondition (ROVER_CHECK): time constant >= 0, accel and rate limits > 0 (the
  /// config loader rejects other values from users).
  explicit Drivetrain(const DrivetrainOptions& options);

  /// Advances the motors by dt_s (> 0; else nothing moves) toward `setpoint_radps`
  /// (non-finite entries count as 0) or, with enable = false, to zero at the
  /// acceleration limit. Returns the actual rates after the step.
  const model::WheelRates& Step(const model::WheelRates& setpoint_radps, bool enable, double dt_s);

  [[nodiscard]] const model::WheelRates& Rates() const { return rates_radps_; }
  [[nodiscard]] const DrivetrainOptions& Options() const { return options_; }

 private:
  DrivetrainOptions options_;
  model::WheelRates rates_radps_ = model::WheelRates::Zero();
};

}  // namespace rover::sim
