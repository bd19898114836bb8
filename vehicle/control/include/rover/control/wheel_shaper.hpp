#pragma once
// Wheel commands a drivetrain can follow (docs/CONTROL.md "Wheel commands"): every
// wheel's commanded rate moves toward the model's rate by at most an acceleration
// limit times the period, and the model's singular flag gets hysteresis on |B_ii|
// (enter below the model's tolerance, leave only above `singular_exit_b`). A disabled
// cycle (e-stop, plant fault, no estimate) zeroes the wheels at once, and a cycle that
// is not `driving` (a watchdog or stop ramp, which has its own deceleration limit and
// deadline) follows the model unshaped: the limit shapes driving, never a stop.
// Pure, allocation-free.
#include <Eigen/Core>

namespace rover::control {

using WheelVector = Eigen::Matrix<double, 6, 1>;

struct WheelShaperOptions {
  /// Largest change of one wheel's commanded rate per second [rad/s^2]. 12 rad/s^2 is
  /// 2.9 m/s^2 at the 0.24 m rim: 3.6 times the body's acceleration limit, so it never
  /// limits a commanded ramp, only the model's jumps.
  double wheel_accel_limit_radps2 = 12.0;
  /// The singular flag, once raised, clears only when min |B_ii| exceeds this and the
  /// model no longer flags the configuration.
  double singular_exit_b = 0.03;
};

class WheelShaper {
 public:
  explicit WheelShaper(WheelShaperOptions options = {}) : options_(options) {}

  /// One cycle: `target` the model's rates, `model_singular` and `b_min_abs` from the
  /// same evaluation, `enabled` false for a fail-safe zero, `driving` false for an
  /// unshaped stop ramp. Returns the command.
  const WheelVector& Step(const WheelVector& target, bool model_singular, double b_min_abs, bool enabled,
                          double dt_s, bool driving = true);

  [[nodiscard]] const WheelVector& command() const { return command_; }
  /// The singular flag with hysteresis.
  [[nodiscard]] bool singular() const { return singular_; }
  /// Some wheel was held back by the acceleration limit in the last cycle.
  [[nodiscard]] bool limited() const { return limited_; }
  [[nodiscard]] const WheelShaperOptions& options() const { return options_; }

 private:
  WheelShaperOptions options_;
  WheelVector command_ = WheelVector::Zero();
  bool singular_ = false;
  bool limited_ = false;
};

}  // namespace rover::control
