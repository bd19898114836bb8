#pragma once
// The vehicle's fixed-rate control loop, without DDS (docs/VEHICLE.md): the command
// path that the DDS listener threads share with the loop, the guard that commands zero
// wheels on every way out of the loop, and the loop itself. main.cpp wires the DDS
// endpoints and the state publisher to it; the tests drive it with test plants.
#include <atomic>
#include <cstdint>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/common/pi_mutex.hpp"
#include "rover/common/stats.hpp"
#include "rover/control/command.hpp"
#include "rover/control/controller.hpp"
#include "rover/hw/plant.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"

namespace rover::vehicle {

/// What the control loop hands over once per diagnostics period (copied whole: the
/// stats buffers keep their capacity, so the copy does not allocate).
struct LoopDiagnostics {
  RollingStats period_s{1000};
  RollingStats compute_s{1000};
  RollingStats plant_s{1000};
  control::Counters counters;
  uint64_t cycles = 0;
  uint64_t missed_deadlines = 0;
  double command_rate_hz = 0.0;
  hw::Health plant;
  int64_t stamp_ns = 0;
};

/// Where the loop's state and diagnostics go (the app: StatePublisher, a thread that
/// writes them to DDS). Called on the loop thread: copy and return, never block on I/O.
class StateSink {
 public:
  virtual ~StateSink() = default;
  virtual void PostState(const CycleOutput& out) = 0;
  virtual void PostDiagnostics(const LoopDiagnostics& diagnostics) = 0;
  /// Every cycle, once the estimate has seen the plant's new sensor frames (the
  /// simulator's truth is of the same instant): scoring, never I/O. Default: nothing.
  virtual void OnObserved(const CycleOutput& /*out*/) {}
};

/// What the DDS listener threads share with the loop, under one lock with priority
/// inheritance (the loop thread may be SCHED_FIFO, the listeners are not;
/// rover/common/pi_mutex.hpp): the controller, and on the event-driven path (a plant
/// that takes setpoints between cycles, docs/CONTROL.md) the setpoint write, so that
/// setpoints reach the plant in the order they were computed.
class CommandPath {
 public:
  CommandPath(VehicleCycle& cycle, hw::Plant& plant, bool event_driven);
  CommandPath(const CommandPath&) = delete;
  CommandPath& operator=(const CommandPath&) = delete;

  // Listener side: each takes the lock. An accepted command goes to the plant at once
  // on the event path.
  void OnCommand(const control::BodyTwistCommand& cmd);
  void OnCmdVel(const control::CmdVel& cmd);
  void OnEmergencyStop(const control::EmergencyStop& estop);

  /// Zero wheel rates to the plant, under the lock, and no event-path setpoint after
  /// it. May throw what the plant's Apply throws.
  void StopWheels(double dt_s);

  /// The setpoint to the plant, its refusal kept (last_apply_failed) and logged once per
  /// change. With the event path, call with the lock held (setpoints in order).
  void Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s);
  /// The plant refused the last setpoint: the loop stops as for an unhealthy plant.
  [[nodiscard]] bool last_apply_failed() const { return apply_failed_.load(); }

  [[nodiscard]] rover::PiMutex& mutex() { return mutex_; }
  [[nodiscard]] bool event_path() const { return event_path_; }
  [[nodiscard]] uint64_t commands_received() const { return commands_received_.load(); }
  [[nodiscard]] VehicleCycle& cycle() { return cycle_; }
  [[nodiscard]] hw::Plant& plant() { return plant_; }

 private:
  void ApplyNowLocked();

  VehicleCycle& cycle_;
  hw::Plant& plant_;
  const bool event_path_;
  rover::PiMutex mutex_;
  bool shutting_down_ = false;  // under mutex_
  std::atomic<bool> apply_failed_{false};
  std::atomic<uint64_t> commands_received_{0};
};

/// Commands zero wheels when it goes out of scope, whatever the way out: a return, a
/// stop request (signal, duration) or an exception. StopWheels() does it early (the
/// normal shutdown, before the final state is published); the destructor then does
/// nothing, or retries if that attempt threw. Never throws from the destructor.
class WheelZeroGuard {
 public:
  WheelZeroGuard(CommandPath& commands, double period_s) : commands_(commands), period_s_(period_s) {}
  ~WheelZeroGuard();
  WheelZeroGuard(const WheelZeroGuard&) = delete;
  WheelZeroGuard& operator=(const WheelZeroGuard&) = delete;
  void StopWheels();

 private:
  CommandPath& commands_;
  double period_s_;
  bool stopped_ = false;
};

/// The loop's schedule, from the configuration's rates.
struct LoopSchedule {
  double period_s = 0.01;
  int64_t period_ns = 10000000;
  int64_t spin_ns = 0;  ///< busy-wait before each deadline (0: sleep)
  bool warm = false;    ///< rehearse the cycle at the start of the spin window
  int state_every = 2;  ///< cycles per rt/rover/state slot
  int64_t diag_period_ns = 1000000000;
  double duration_s = 0.0;  ///< 0: until stopped

  [[nodiscard]] static LoopSchedule From(const VehicleConfig& config);
};

class ControlLoop {
 public:
  ControlLoop(const VehicleConfig& config, const Clock& clock, CommandPath& commands, StateSink& sink);

  /// Runs at the configured rate on absolute deadlines (docs/CONTROL.md "The loop and
  /// its threads") until `stop` or the configured duration, then commands zero wheels
  /// and posts the final state (mode STOPPED, "vehicle shutting down"). On every way
  /// out, an exception included (it propagates after), the plant's last command is
  /// zero wheels (WheelZeroGuard).
  void Run(const std::atomic<bool>& stop);

  /// One control-loop step, woken at wake_ns: plant health, the cycle's commands ->
  /// limits -> inverse model, the wheel rates to the plant, the new sensor frames into
  /// the estimator, timing statistics, and the state / diagnostics when due.
  void Step(int64_t wake_ns);

  [[nodiscard]] uint64_t cycles() const { return cycles_; }
  [[nodiscard]] uint64_t missed_deadlines() const { return missed_; }

 private:
  void LogModeChange(const CycleOutput& out);
  void PostDiagnostics(const hw::Health& plant);
  void PostShutdownState();

  const Clock& clock_;
  CommandPath& commands_;
  VehicleCycle& cycle_;
  hw::Plant& plant_;
  StateSink& sink_;
  const LoopSchedule schedule_;
  RollingStats period_stats_{1000}, compute_stats_{1000}, plant_stats_{1000};
  std::vector<hw::SensorFrame> frames_;
  control::Counters counters_;  // copied under the command lock when diagnostics are due
  LoopDiagnostics diagnostics_;
  uint64_t cycles_ = 0;
  uint64_t missed_ = 0;
  uint64_t commands_at_last_diag_ = 0;
  control::Mode last_mode_ = control::Mode::kStarting;
  int64_t last_cycle_ns_ = 0;
  int64_t next_diag_ns_ = 0;
};

}  // namespace rover::vehicle
