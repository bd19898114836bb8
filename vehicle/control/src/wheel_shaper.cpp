// Wheel acceleration limit and singular-flag hysteresis: see the header.
#include "rover/control/wheel_shaper.hpp"

#include <algorithm>
#include <cmath>

namespace rover::control {

const WheelVector& WheelShaper::Step(const WheelVector& target, bool model_singular, double b_min_abs,
                                     bool enabled, double dt_s, bool driving) {
  if (model_singular) {
    singular_ = true;
  } else if (singular_ && b_min_abs > options_.singular_exit_b) {
    singular_ = false;
  }
  limited_ = false;
  if (!enabled || !target.allFinite()) {
    command_.setZero();  // fail safe: at once, not ramped
    return command_;
  }
  if (!driving) {
    command_ = target;
    return command_;
  }
  const double dt = std::isfinite(dt_s) && dt_s > 0.0 ? dt_s : 0.0;
  const double step = options_.wheel_accel_limit_radps2 * dt;
  for (int i = 0; i < 6; ++i) {
    const double d = target(i) - command_(i);
    if (std::abs(d) > step) {
      command_(i) += std::copysign(step, d);
      limited_ = true;
    } else {
      command_(i) = target(i);
    }
  }
  return command_;
}

}  // namespace rover::control
