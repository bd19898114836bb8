#pragma once
// The plant contract on the wire (docs/DRIVERS.md): rover::hw's sensor frame and wheel
// setpoints as the IDL types of rt/rover/sensors and rt/rover/wheel_cmd. The one place
// where the two meet, for the vehicle's DDS plant, rover-sim and any driver. Plain
// conversions, no checks: what a frame must satisfy is the vehicle's to judge
// (rover/vehicle/frame_gate.hpp).
#include <array>
#include <cstdint>
#include <string>

#include "rover/hw/sensor_frame.hpp"
#include "rover_msgs.h"

namespace rover::hw {

/// A wheel setpoint as the drivers receive it.
struct WheelSetpoint {
  int64_t stamp_ns = 0;  ///< when the vehicle computed it [ns since epoch]
  uint64_t seq = 0;
  bool enable = false;  ///< false: brake to zero whatever the rates say
  std::array<double, 6> wheel_rate_radps{};
};

/// `frame` as a driver publishes it. Its stamp_s becomes stamp_ns (the drivers' clock)
/// and its seq the frame's; dt_s is not on the wire (the vehicle derives it).
void ToWire(const SensorFrame& frame, const std::string& vehicle_id, msg::SensorFrame* out);

/// What the wire says, unchecked: stamp_s and seq from the frame, dt_s = 0.
[[nodiscard]] SensorFrame FromWire(const msg::SensorFrame& in);

void ToWire(const WheelSetpoint& setpoint, const std::string& vehicle_id, msg::WheelCommand* out);
[[nodiscard]] WheelSetpoint FromWire(const msg::WheelCommand& in);

}  // namespace rover::hw
