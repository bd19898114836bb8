#pragma once
// Per-axis velocity and acceleration limits on the body twist (deceleration
// separate from acceleration), applied every control cycle.
#include <array>

#include "rover/control/command.hpp"

namespace rover::control {

struct AxisLimit {
  double max_abs = 0.0;     ///< |value| limit [m/s or rad/s]; 0 = axis not commandable
  double max_accel = 0.0;   ///< while |value| grows [m/s^2 or rad/s^2]
  double max_decel = 0.0;   ///< while |value| shrinks (normal driving)
  double stop_decel = 0.0;  ///< watchdog/stop ramps (how hard the platform can brake)
};

/// Defaults for the RobuRoc-like platform. Lateral velocity and roll rate are not
/// kinematically controllable (MODEL.md: mobility 4), so their limits are zero.
/// vz (lifting the central pod by driving the end pods together) is feasible only
/// while the central wheels can unload: a small limit.
/// stop_decel is how hard a watchdog or disable stop brakes: the default stops
/// 0.5 m/s within one 100 Hz cycle, so that a vehicle that loses its operator has
/// zero wheel rates within cmd_timeout + 2 periods. Set it to the platform's real
/// braking capability.
struct TwistLimits {
  std::array<AxisLimit, 6> axes{{
      {0.0, 0.0, 0.0, 100.0},  // wx
      {0.3, 1.0, 2.0, 100.0},  // wy
      {1.0, 2.0, 4.0, 100.0},  // wz
      {1.0, 0.8, 1.5, 50.0},   // vx
      {0.0, 0.0, 0.0, 50.0},   // vy
      {0.1, 0.3, 0.5, 50.0},   // vz
  }};
};

/// Result of clamping a requested twist to the velocity limits.
struct ClampResult {
  Twist twist = Twist::Zero();
  bool clamped = false;  ///< some axis exceeded its limit (reported, counted)
};

/// Clamps each axis to [-max_abs, max_abs] (the vehicle reports out-of-range
/// commands instead of rejecting them: the operator's intent is kept in direction).
[[nodiscard]] ClampResult ClampToLimits(const Twist& requested, const TwistLimits& limits);

/// Moves `current` toward `target` by at most the acceleration (or deceleration,
/// when the magnitude shrinks or the sign flips) limit times dt.
/// `stopping` selects stop_decel instead of max_decel.
[[nodiscard]] Twist RateLimit(const Twist& current, const Twist& target, double dt_s,
                              const TwistLimits& limits, bool stopping);

}  // namespace rover::control
