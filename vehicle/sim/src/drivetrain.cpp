#include "rover/sim/drivetrain.hpp"

#include <algorithm>
#include <cmath>

#include "rover/common/status.hpp"

namespace rover::sim {

Drivetrain::Drivetrain(const DrivetrainOptions& options) : options_(options) {
  ROVER_CHECK(options.time_constant_s >= 0.0 && std::isfinite(options.time_constant_s),
              "drivetrain time constant must be finite and >= 0");
  ROVER_CHECK(options.accel_limit_radps2 > 0.0 && std::isfinite(options.accel_limit_radps2),
              "drivetrain acceleration limit must be finite and > 0");
  ROVER_CHECK(options.rate_limit_radps > 0.0 && std::isfinite(options.rate_limit_radps),
              "drivetrain rate limit must be finite and > 0");
}

const model::WheelRates& Drivetrain::Step(const model::WheelRates& setpoint_radps, bool enable, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return rates_radps_;
  const double max_change = options_.accel_limit_radps2 * dt_s;
  const double lim = options_.rate_limit_radps;
  // The exact step response of the lag over dt (not Euler): stable for any dt, and
  // 1 - 1/e of a step after one time constant whatever the step rate.
  const double lag_gain =
      options_.time_constant_s > 0.0 ? 1.0 - std::exp(-dt_s / options_.time_constant_s) : 1.0;
  for (Eigen::Index i = 0; i < rates_radps_.size(); ++i) {
    const double rate = rates_radps_(i);
    double change = 0.0;
    if (enable) {
      const double v = setpoint_radps(i);
      const double target = std::isfinite(v) ? std::clamp(v, -lim, lim) : 0.0;
      change = (target - rate) * lag_gain;
    } else {
      // A brake is not the speed loop: it decelerates at the drive's limit to zero.
      change = -rate;
    }
    rates_radps_(i) = std::clamp(rate + std::clamp(change, -max_change, max_change), -lim, lim);
  }
  return rates_radps_;
}

}  // namespace rover::sim
