#pragma once
// The driver's loop: at a fixed rate, sample the hardware into a sensor frame and
// publish it on rt/rover/sensors, and command the wheels from the newest setpoint of
// rt/rover/wheel_cmd through the driver's own watchdog (docs/DRIVERS.md). Hardware
// specifics stay behind HardwareInterface; nothing here needs changing for new hardware.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "hardware_interface.hpp"
#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"
#include "wheel_watchdog.hpp"

namespace rover::driver {

struct DriverOptions {
  std::string vehicle_id = "rover1";  ///< frames carry it; setpoints for others are ignored
  double rate_hz = 200.0;             ///< sensor frames per second (the vehicle expects 200)
  double duration_s = 0.0;            ///< stop after this long; 0 = until SIGINT/SIGTERM
  double setpoint_timeout_s = 0.2;    ///< no setpoint for this long: brake to zero
};

/// What the driver saw, logged when it stops.
struct DriverCounters {
  uint64_t frames_published = 0;
  uint64_t frames_not_written = 0;  ///< DDS refused the write
  uint64_t setpoints_accepted = 0;
  uint64_t setpoints_other_vehicle = 0;  ///< for another vehicle_id: ignored
  uint64_t setpoints_rejected = 0;       ///< a non-finite rate: ignored
  uint64_t watchdog_timeouts = 0;        ///< setpoints stopped while the wheels followed them
  uint64_t late_periods = 0;             ///< the loop woke after the next period had begun
};

class Driver {
 public:
  /// The driver on `participant` (which must outlive it), or the Status of the DDS
  /// endpoint that could not be created.
  [[nodiscard]] static Result<std::unique_ptr<Driver>> Create(dds::Participant& participant,
                                                              HardwareInterface& hardware,
                                                              const DriverOptions& options);

  /// Runs the loop until *stop is set or the duration has passed, then brakes the
  /// wheels to zero (on every way out, also an exception from the hardware).
  void Run(const std::atomic<bool>& stop);

  [[nodiscard]] DriverCounters counters() const;

 private:
  Driver(HardwareInterface& hardware, const DriverOptions& options);
  void OnSetpoint(const msg::WheelCommand& command);
  void PublishFrame();
  void CommandWheels();

  HardwareInterface& hardware_;
  DriverOptions options_;
  uint64_t seq_ = 0;
  hw::SensorFrame frame_;  // reused each period: no allocation in the loop
  msg::SensorFrame wire_;

  mutable std::mutex mutex_;  // the watchdog and counters: DDS's listener thread and the loop
  WheelWatchdog watchdog_;
  DriverCounters counters_;

  std::unique_ptr<dds::Writer<msg::SensorFramePubSubType>> frames_;
  std::unique_ptr<dds::Reader<msg::WheelCommandPubSubType>> setpoints_;  // last: destroyed first
};

}  // namespace rover::driver
