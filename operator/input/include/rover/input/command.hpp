#pragma once
// Plain command values shared by every command source (mission script, keyboard,
// joystick). No DDS here: the operator app converts a Command into
// rover::msg::BodyTwistCommand / EmergencyStop at the edge.
#include <string_view>

namespace rover::input {

/// Body twist V_WB_B at O, expressed in B: [omega; v] with named fields.
/// Only vx, vz, wy, wz are controllable on this rover (docs/MODEL.md); the
/// others are carried so the wire message is filled explicitly.
struct BodyTwist {
  double wx_radps = 0.0;
  double wy_radps = 0.0;
  double wz_radps = 0.0;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double vz_mps = 0.0;

  [[nodiscard]] bool IsZero() const {
    return wx_radps == 0.0 && wy_radps == 0.0 && wz_radps == 0.0 && vx_mps == 0.0 && vy_mps == 0.0 &&
           vz_mps == 0.0;
  }
  friend bool operator==(const BodyTwist& a, const BodyTwist& b) {
    return a.wx_radps == b.wx_radps && a.wy_radps == b.wy_radps && a.wz_radps == b.wz_radps &&
           a.vx_mps == b.vx_mps && a.vy_mps == b.vy_mps && a.vz_mps == b.vz_mps;
  }
  friend bool operator!=(const BodyTwist& a, const BodyTwist& b) { return !(a == b); }
};

/// One-shot e-stop request a source asks the app to send on rt/rover/estop.
enum class EstopAction {
  kNone,
  kEngage,  ///< EmergencyStop{engaged = true}
  kClear,   ///< EmergencyStop{engaged = false} (the vehicle then needs a fresh enabled command)
};

[[nodiscard]] std::string_view ToString(EstopAction action);

/// What a source wants published on rt/rover/cmd right now.
struct Command {
  BodyTwist twist;      ///< zero whenever enable is false
  bool enable = false;  ///< BodyTwistCommand.enable
};

}  // namespace rover::input
