#pragma once
// Plain command types of the control layer (no DDS: the app converts from IDL).
// Twists are model::Twist, V_WB_B, indexed by model::TwistAxis.
#include "rover/model/spatial.hpp"

#include <cstdint>
#include <string>

namespace rover::control {

using model::Twist;

/// rt/rover/cmd (BodyTwistCommand), as the controller sees it.
struct BodyTwistCommand {
  std::string vehicle_id;
  int64_t stamp_ns = 0;  ///< sender's wall clock [ns since epoch]
  uint64_t seq = 0;
  std::string operator_id;
  Twist twist = Twist::Zero();
  bool enable = false;
  /// The operator overrides the vehicle's speed assistance (docs/ASSIST.md).
  bool assist_override = false;
};

/// rt/cmd_vel (ROS 2 Twist): no id, stamp or seq; freshness is by arrival only.
/// As a ROS 2 TwistStamped (stamped = true) its header stamp is checked as well.
struct CmdVel {
  Twist twist = Twist::Zero();
  bool stamped = false;
  int64_t stamp_ns = 0;  ///< header.stamp [ns since epoch], with stamped
};

/// rt/rover/estop.
struct EmergencyStop {
  std::string vehicle_id;
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  std::string operator_id;
  bool engaged = false;
  std::string reason;
};

}  // namespace rover::control
