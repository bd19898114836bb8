#pragma once
// The driver's own watchdog on rt/rover/wheel_cmd. The vehicle stops the wheels itself
// when it loses its commands, but when the vehicle process dies, hangs or loses the
// network, only the driver is left to stop them: without a fresh, enabled setpoint it
// brakes to zero. Pure (no DDS, no clock of its own), so it is tested without processes.
#include <cmath>
#include <cstdint>

#include "hardware_interface.hpp"
#include "rover/hw/wire.hpp"

namespace rover::driver {

class WheelWatchdog {
 public:
  /// timeout_ns: the longest a setpoint stays in force (0.2 s: twenty periods of the
  /// vehicle's 100 Hz loop, so a few lost best-effort samples never stop the rover).
  explicit WheelWatchdog(int64_t timeout_ns) : timeout_ns_(timeout_ns) {}

  /// A setpoint that arrived at received_ns on the driver's monotonic clock (its
  /// stamp_ns is the vehicle's clock, which the driver cannot trust to match its own).
  /// False, and the watchdog not refreshed, for a non-finite rate: such a setpoint is
  /// a fault on the vehicle's side, never a speed.
  [[nodiscard]] bool Accept(const hw::WheelSetpoint& setpoint, int64_t received_ns) {
    for (const double rate : setpoint.wheel_rate_radps) {
      if (!std::isfinite(rate)) return false;
    }
    last_ = setpoint;
    last_received_ns_ = received_ns;
    have_setpoint_ = true;
    return true;
  }

  /// The rates to command at now_ns: the last setpoint's while it is fresh and enabled,
  /// zero otherwise. Counts each change from following setpoints to braking because
  /// they stopped (a timeout), not the braking an enable = false asks for.
  [[nodiscard]] WheelRates RatesAt(int64_t now_ns) {
    const bool fresh = have_setpoint_ && now_ns - last_received_ns_ <= timeout_ns_;
    if (!fresh && following_) ++timeouts_;
    following_ = fresh && last_.enable;
    return following_ ? last_.wheel_rate_radps : WheelRates{};
  }

  /// How often the setpoints stopped while the wheels were following them.
  [[nodiscard]] uint64_t timeouts() const { return timeouts_; }

 private:
  int64_t timeout_ns_;
  hw::WheelSetpoint last_;
  int64_t last_received_ns_ = 0;
  bool have_setpoint_ = false;
  bool following_ = false;
  uint64_t timeouts_ = 0;
};

}  // namespace rover::driver
