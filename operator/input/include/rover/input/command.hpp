#pragma once
// Plain command values shared by every command source (mission script, keyboard,
// joystick). No DDS here: the operator app converts a Command into
// rover::msg::BodyTwistCommand / EmergencyStop at the edge. The twist is the model's
// body twist V_WB_B; only vx, vz, wy, wz are controllable on this rover
// (docs/MODEL.md), the others are carried so the wire message is filled explicitly.
#include "rover/model/spatial.hpp"

#include <string_view>

namespace rover::input {

/// One-shot e-stop request a source asks the app to send on rt/rover/estop.
enum class EstopAction {
  kNone,
  kEngage,  ///< EmergencyStop{engaged = true}
  kClear,   ///< EmergencyStop{engaged = false} (the vehicle then needs a fresh enabled command)
};

[[nodiscard]] std::string_view ToString(EstopAction action);

/// What a source wants published on rt/rover/cmd right now.
struct Command {
  model::Twist twist;   ///< zero whenever enable is false
  bool enable = false;  ///< BodyTwistCommand.enable
};

}  // namespace rover::input
