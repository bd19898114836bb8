#include "rover/input/keyboard_teleop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rover::input {

KeyboardTeleop::KeyboardTeleop(KeyboardTeleopOptions options)
    : options_(options),
      linear_speed_mps_(options.linear_speed_mps),
      angular_speed_radps_(options.angular_speed_radps) {}

// teleop_twist_keyboard's moveBindings restricted to the rover's controllable
// rates: (x, z, yaw). Note its sign choice for '.' and 'm' (reverse turning).
std::optional<KeyboardTeleop::Motion> KeyboardTeleop::MotionFor(char key) {
  switch (key) {
    case 'i': return Motion{1, 0, 0};
    case 'o': return Motion{1, 0, -1};
    case 'j': return Motion{0, 0, 1};
    case 'l': return Motion{0, 0, -1};
    case 'u': return Motion{1, 0, 1};
    case ',': return Motion{-1, 0, 0};
    case '.': return Motion{-1, 0, 1};
    case 'm': return Motion{-1, 0, -1};
    case 't': return Motion{0, 1, 0};
    case 'b': return Motion{0, -1, 0};
    default: return std::nullopt;
  }
}

KeyEffect KeyboardTeleop::OnKey(char key, double t_s) {
  if (!std::isfinite(t_s)) return KeyEffect::kIgnored;
  if (const auto motion = MotionFor(key)) {
    // Same key again while it still moves: auto-repeat (or a re-press), so the
    // short timeout applies; a new key gets the first-press grace.
    const bool continuing = moving_ && key == last_key_ && t_s <= hold_until_s_;
    motion_ = *motion;
    double hold_s = options_.key_timeout_s;
    if (!continuing) hold_s = std::max(hold_s, options_.first_press_hold_s);
    hold_until_s_ = std::max(continuing ? hold_until_s_ : t_s, t_s + hold_s);
    moving_ = true;
    last_key_ = key;
    last_key_s_ = t_s;
    return KeyEffect::kMotion;
  }
  last_key_ = key;
  last_key_s_ = t_s;
  auto scale = [&](double linear, double angular) {
    linear_speed_mps_ =
        std::clamp(linear_speed_mps_ * linear, options_.min_speed, options_.max_linear_speed_mps);
    angular_speed_radps_ =
        std::clamp(angular_speed_radps_ * angular, options_.min_speed, options_.max_angular_speed_radps);
    return KeyEffect::kSpeedChange;
  };
  const double up = options_.speed_step_up;
  const double down = options_.speed_step_down;
  switch (key) {
    case 'k':
    case ' ': moving_ = false; return KeyEffect::kStop;
    case 'q': return scale(up, up);
    case 'z': return scale(down, down);
    case 'w': return scale(up, 1.0);
    case 'x': return scale(down, 1.0);
    case 'e': return scale(1.0, up);
    case 'c': return scale(1.0, down);
    case 'p':
      moving_ = false;
      pending_estop_ = EstopAction::kEngage;
      return KeyEffect::kEstop;
    case 'r':
      moving_ = false;
      pending_estop_ = EstopAction::kClear;
      return KeyEffect::kClearEstop;
    case 'Q':
    case '\x03':  // Ctrl-C when ISIG is off
    case '\x04':  // Ctrl-D
      moving_ = false;
      quit_ = true;
      return KeyEffect::kQuit;
    default:
      // Any other key (including escape sequences of arrow keys) stops, as in
      // teleop_twist_keyboard: an unexpected key should never keep the rover moving.
      moving_ = false;
      return KeyEffect::kIgnored;
  }
}

Command KeyboardTeleop::CommandAt(double t_s) const {
  Command command;
  if (!moving_ || !(t_s <= hold_until_s_)) return command;  // NaN t also stops
  command.enable = true;
  command.twist[model::kVx] = motion_.x * linear_speed_mps_;
  command.twist[model::kVz] = motion_.z * linear_speed_mps_ * options_.vertical_fraction;
  command.twist[model::kWz] = motion_.yaw * angular_speed_radps_;
  return command;
}

EstopAction KeyboardTeleop::TakeEstopAction() {
  const EstopAction action = pending_estop_;
  pending_estop_ = EstopAction::kNone;
  return action;
}

std::string KeyboardTeleop::StatusLine() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "speed %.2f m/s  turn %.2f rad/s", linear_speed_mps_, angular_speed_radps_);
  return buf;
}

const char* KeyboardTeleop::HelpText() {
  return "Moving around:        u i o\n"
         "                      j k l\n"
         "                      m , .\n"
         "t/b : up/down (vz)    k or space : stop\n"
         "q/z : all speeds +/-10%   w/x : linear only   e/c : angular only\n"
         "p : ENGAGE E-STOP     r : clear e-stop     Q or Ctrl-C : quit\n"
         "Motion stops shortly after the key is released.\n";
}

}  // namespace rover::input
