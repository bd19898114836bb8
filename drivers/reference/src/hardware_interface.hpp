#pragma once
// What a team fills in for its hardware: read every device once into a sensor frame,
// command the six wheel rates. The driver's loop (driver.hpp) does the rest: the fixed
// rate, the stamp, seq, the DDS topics and the setpoint watchdog (docs/DRIVERS.md).
#include <array>

#include "rover/common/status.hpp"
#include "rover/hw/sensor_frame.hpp"

namespace rover::driver {

/// Wheel rates in the wheel order of rover/model/geometry.hpp: [front right, front
/// left, central right, central left, rear right, rear left] [rad/s].
using WheelRates = std::array<double, 6>;

class HardwareInterface {
 public:
  virtual ~HardwareInterface() = default;

  /// Opens the buses and devices before the loop starts. A Status naming the device
  /// that failed (kUnavailable) makes the driver exit 1 without publishing anything.
  [[nodiscard]] virtual Status Open() = 0;

  /// Samples every device now, into *frame. The loop has already set frame->stamp_s
  /// (the wall clock at this call) and seq, and every device's valid flag to false: set
  /// a device's flag only when it was read this time and its values are good, and leave
  /// the others false (a lost IMU must not stop the frame of the rest). Units and frames:
  /// rover/hw/sensor_frame.hpp. If the hardware stamps its samples itself, overwrite
  /// stamp_s with that time on the wall clock [s since the epoch]. Called at the
  /// driver's rate; must not block for longer than a fraction of the period.
  virtual void Read(hw::SensorFrame* frame) = 0;

  /// Commands the wheel rates [rad/s]; all zero means brake to standstill. Called once
  /// per period after Read, and once more with zeros when the driver stops.
  virtual void WriteWheelRates(const WheelRates& rates_radps) = 0;
};

}  // namespace rover::driver
