#include "rover/control/limits.hpp"

#include <algorithm>
#include <cmath>

namespace rover::control {

ClampResult ClampToLimits(const Twist& requested, const TwistLimits& limits) {
  ClampResult out;
  for (int i = 0; i < 6; ++i) {
    const double lim = limits.axes[static_cast<std::size_t>(i)].max_abs;
    const double v = requested.coeffs()[i];
    const double c = std::clamp(v, -lim, lim);
    // A tiny tolerance so that a command exactly at the limit is not "clamped".
    if (std::abs(c - v) > 1e-12) out.clamped = true;
    out.twist.coeffs()[i] = c;
  }
  return out;
}

Twist RateLimit(const Twist& current, const Twist& target, double dt_s, const TwistLimits& limits,
                bool stopping) {
  Twist out = current;
  for (int i = 0; i < 6; ++i) {
    const AxisLimit& lim = limits.axes[static_cast<std::size_t>(i)];
    const double cur = current.coeffs()[i];
    const double tgt = target.coeffs()[i];
    const double delta = tgt - cur;
    // Speeding up = moving away from zero in the same direction; everything else
    // (slowing, reversing through zero) is braking first.
    const bool speeding_up = (cur * tgt >= 0.0) && (std::abs(tgt) > std::abs(cur));
    double rate = speeding_up ? lim.max_accel : (stopping ? lim.stop_decel : lim.max_decel);
    if (stopping) rate = std::max(rate, lim.max_decel);
    const double step = rate * dt_s;
    if (std::abs(delta) <= step) {
      out.coeffs()[i] = tgt;
    } else if (!speeding_up && cur * tgt < 0.0 && std::abs(cur) <= step) {
      // Crossing zero within this step: stop at zero, accelerate from next cycle.
      out.coeffs()[i] = 0.0;
    } else {
      out.coeffs()[i] = cur + std::copysign(step, delta);
    }
  }
  return out;
}

}  // namespace rover::control
