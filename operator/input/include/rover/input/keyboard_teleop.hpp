#pragma once
// Keyboard teleoperation, teleop_twist_keyboard style, as a pure state machine:
// the app feeds key bytes with their arrival time and asks for the command at
// any time t. A terminal reports no key-up events, so motion stops when no
// motion key has arrived for key_timeout_s (auto-repeat keeps a held key alive).
//
//   u i o      i/,: forward/back   j/l: turn left/right (wz)
//   j k l      u/o: forward + turn  m/.: back + turn   (teleop_twist_keyboard's signs)
//   m , .      t/b: up/down (vz)    k or space: stop
//   q/z: all speeds x1.1 / x0.9   w/x: linear only   e/c: angular only
//   p: engage e-stop   r: clear e-stop   Ctrl-C or Q: quit
#include <cstdint>
#include <optional>
#include <string>

#include "rover/input/command.hpp"

namespace rover::input {

struct KeyboardTeleopOptions {
  double linear_speed_mps = 0.5;      ///< initial |vx| for a motion key (teleop default)
  double angular_speed_radps = 1.0;   ///< initial |wz|
  double vertical_fraction = 0.2;     ///< |vz| = vertical_fraction * linear speed (t/b keys)
  double max_linear_speed_mps = 2.0;  ///< q/w never step above this
  double max_angular_speed_radps = 3.0;
  double min_speed = 0.01;  ///< z/x/c never step below this (m/s or rad/s)
  double speed_step_up = 1.1;
  double speed_step_down = 0.9;
  /// Motion stops this long after the last motion key [s] (key-repeat timeout).
  double key_timeout_s = 0.3;
  /// The first press of a key gets at least this long [s]: terminals wait
  /// ~0.25-0.6 s before auto-repeat starts, so a held key would otherwise
  /// stutter once. 0 disables the grace.
  double first_press_hold_s = 0.6;
};

/// What one key did (for the app's status line and logging).
enum class KeyEffect { kIgnored, kMotion, kStop, kSpeedChange, kEstop, kClearEstop, kQuit };

class KeyboardTeleop {
 public:
  explicit KeyboardTeleop(KeyboardTeleopOptions options = {});

  /// Feeds one byte read from the terminal at monotonic time t_s.
  KeyEffect OnKey(char key, double t_s);

  /// Command at time t_s (>= the last key's time): the motion key's twist,
  /// or disabled zero once the key timed out or after stop.
  [[nodiscard]] Command CommandAt(double t_s) const;

  /// E-stop request raised by the last p/r key, cleared by the call.
  [[nodiscard]] EstopAction TakeEstopAction();
  [[nodiscard]] bool quit_requested() const { return quit_; }
  [[nodiscard]] double linear_speed_mps() const { return linear_speed_mps_; }
  [[nodiscard]] double angular_speed_radps() const { return angular_speed_radps_; }
  /// One-line status, e.g. "speed 0.50 m/s  turn 1.00 rad/s".
  [[nodiscard]] std::string StatusLine() const;
  /// The key help text above, for the app to print.
  [[nodiscard]] static const char* HelpText();

 private:
  struct Motion {
    double x = 0.0;  ///< forward sign
    double z = 0.0;  ///< vertical sign
    double yaw = 0.0;
  };
  static std::optional<Motion> MotionFor(char key);

  KeyboardTeleopOptions options_;
  double linear_speed_mps_;
  double angular_speed_radps_;
  Motion motion_;
  bool moving_ = false;
  char last_key_ = 0;
  double last_key_s_ = 0.0;
  double hold_until_s_ = 0.0;  ///< motion ends after this time
  EstopAction pending_estop_ = EstopAction::kNone;
  bool quit_ = false;
};

}  // namespace rover::input
