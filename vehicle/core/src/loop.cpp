#include "rover/vehicle/loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <mutex>

#include "rover/common/log.hpp"

namespace rover::vehicle {

CommandPath::CommandPath(VehicleCycle& cycle, hw::Plant& plant, bool event_driven)
    : cycle_(cycle), plant_(plant), event_path_(event_driven && plant.TakesSetpointsBetweenCycles()) {}

void CommandPath::ApplyNowLocked() {
  if (!event_path_ || shutting_down_) return;
  const auto& a = cycle_.ApplyNow();
  Apply(a.wheel_command_radps, a.wheels_enabled, 0.0);
}

void CommandPath::Apply(const model::WheelRates& wheel_rates_radps, bool enable, double dt_s) {
  const Status applied = plant_.Apply(wheel_rates_radps, enable, dt_s);
  // Logged once per change: a driver that keeps refusing must not flood the log.
  if (applied.ok() == apply_failed_.load()) {
    if (applied.ok()) {
      ROVER_LOG_INFO("plant: the drivers take wheel setpoints again");
    } else {
      ROVER_LOG_ERROR("plant: {}", applied.message());
    }
  }
  apply_failed_.store(!applied.ok());
}

void CommandPath::OnCommand(const control::BodyTwistCommand& cmd) {
  std::lock_guard<rover::PiMutex> lock(mutex_);
  const auto verdict = cycle_.controller().OnCommand(cmd);
  if (verdict != control::Verdict::kOtherVehicle) commands_received_.fetch_add(1);
  if (verdict == control::Verdict::kAccepted || verdict == control::Verdict::kClamped) {
    ApplyNowLocked();
  }
  if (verdict == control::Verdict::kNonFinite || verdict == control::Verdict::kStale) {
    ROVER_LOG_WARN("rt/rover/cmd seq {} from '{}': {}", cmd.seq, cmd.operator_id,
                   control::VerdictName(verdict));
  }
}

void CommandPath::OnCmdVel(const control::CmdVel& cmd) {
  std::lock_guard<rover::PiMutex> lock(mutex_);
  commands_received_.fetch_add(1);
  const auto verdict = cycle_.controller().OnCmdVel(cmd);
  if (verdict == control::Verdict::kNonFinite) {
    ROVER_LOG_WARN("rt/cmd_vel: rejected a non-finite twist");
  } else if (verdict == control::Verdict::kStale) {
    ROVER_LOG_DEBUG("rt/cmd_vel: rejected a stale stamp");
  } else {
    ApplyNowLocked();
  }
}

void CommandPath::OnEmergencyStop(const control::EmergencyStop& estop) {
  std::lock_guard<rover::PiMutex> lock(mutex_);
  if (!cycle_.controller().OnEmergencyStop(estop)) return;
  if (estop.engaged) {
    ROVER_LOG_WARN("E-STOP engaged by '{}': {}", estop.operator_id, estop.reason);
  } else {
    ROVER_LOG_INFO("e-stop cleared by '{}'; waiting for a fresh enabled command", estop.operator_id);
  }
}

void CommandPath::StopWheels(double dt_s) {
  std::lock_guard<rover::PiMutex> lock(mutex_);
  shutting_down_ = true;  // no event-driven setpoint after the zero one
  Apply(model::WheelRates::Zero(), false, dt_s);
}

void WheelZeroGuard::StopWheels() {
  if (stopped_) return;
  commands_.StopWheels(period_s_);
  stopped_ = true;
}

WheelZeroGuard::~WheelZeroGuard() {
  try {
    StopWheels();
  } catch (const std::exception& e) {
    ROVER_LOG_ERROR("could not command zero wheels: {}", e.what());
  } catch (...) {
    ROVER_LOG_ERROR("could not command zero wheels: unknown exception");
  }
}

LoopSchedule LoopSchedule::From(const VehicleConfig& config) {
  LoopSchedule s;
  s.period_s = 1.0 / config.loop_rate_hz;
  s.period_ns = SToNs(s.period_s);
  s.spin_ns = SToNs(config.spin_us * 1e-6);
  s.warm = s.spin_ns > 0 && config.warm_caches;
  s.state_every = std::max(1, static_cast<int>(std::lround(config.loop_rate_hz / config.state_rate_hz)));
  s.diag_period_ns = SToNs(1.0 / config.diagnostics_rate_hz);
  s.duration_s = config.duration_s;
  return s;
}

ControlLoop::ControlLoop(const VehicleConfig& config, const Clock& clock, CommandPath& commands,
                         StateSink& sink)
    : clock_(clock),
      commands_(commands),
      cycle_(commands.cycle()),
      plant_(commands.plant()),
      sink_(sink),
      schedule_(LoopSchedule::From(config)) {
  frames_.reserve(64);
}

void ControlLoop::Run(const std::atomic<bool>& stop) {
  WheelZeroGuard zero_wheels(commands_, schedule_.period_s);
  const int64_t start_ns = clock_.MonotonicNs();
  int64_t next_ns = start_ns + schedule_.period_ns;
  last_cycle_ns_ = start_ns;
  next_diag_ns_ = start_ns + schedule_.diag_period_ns;
  const int64_t end_ns = schedule_.duration_s > 0 ? start_ns + SToNs(schedule_.duration_s) : INT64_MAX;
  while (!stop.load() && clock_.MonotonicNs() < end_ns) {
    if (schedule_.warm) {
      // The spin window starts here: use its first microseconds to bring the cycle's
      // code and data back into the caches, then spin to the deadline.
      SleepUntilMonotonicNs(next_ns - schedule_.spin_ns);
      cycle_.Rehearse();
    }
    SleepUntilMonotonicNs(next_ns, schedule_.spin_ns);
    if (stop.load()) break;
    Step(clock_.MonotonicNs());
    next_ns += schedule_.period_ns;
    const int64_t now_ns = clock_.MonotonicNs();
    if (now_ns > next_ns) {
      // Overran a whole period: count it and re-anchor instead of bursting to catch up.
      missed_ += static_cast<uint64_t>((now_ns - next_ns) / schedule_.period_ns + 1);
      next_ns = now_ns + schedule_.period_ns;
    }
  }
  // Shutdown: zero wheel rates first, then say so (the sink writes everything still
  // pending before it ends).
  zero_wheels.StopWheels();
  PostShutdownState();
}

void ControlLoop::Step(int64_t wake_ns) {
  period_stats_.Add(NsToS(wake_ns - last_cycle_ns_));
  last_cycle_ns_ = wake_ns;
  const double period_s = schedule_.period_s;
  // Read, update, write (ros2_control's order): the command comes from the newest frames.
  // Real drivers publish on their own clock, so computing before reading would act on
  // frames up to a whole period older; the simulator steps inside Apply, so its frames
  // are the previous application's either way. The plant's time (the simulator's
  // substeps, or a DDS write) is measured apart from the vehicle's own compute: with
  // real drivers it is not ours.
  int64_t plant_ns = 0;
  const int64_t read_start_ns = clock_.MonotonicNs();
  frames_.clear();
  plant_.TakeSensorFrames(&frames_);
  plant_ns += clock_.MonotonicNs() - read_start_ns;
  cycle_.Observe(frames_);
  hw::Health health = plant_.CheckHealth();
  // A setpoint the drivers refused: stop as for an unhealthy plant until one is taken.
  if (health.ok && commands_.last_apply_failed()) {
    health = hw::Health::Fault("plant: the drivers refused the last wheel setpoint");
  }
  ++cycles_;
  const bool state_slot = cycles_ % static_cast<uint64_t>(schedule_.state_every) == 0;
  const bool diag_due = wake_ns >= next_diag_ns_;
  const bool event_path = commands_.event_path();
  // The lock covers what the DDS callbacks share (the controller, the estimate Compute
  // hands them; with the event path also the setpoint write) and nothing else: the
  // estimator and the cycle's output are this thread's alone.
  const CycleOutput* computed = nullptr;
  int64_t apply_start_ns = 0;
  {
    std::lock_guard<rover::PiMutex> lock(commands_.mutex());
    computed = &cycle_.Compute(period_s, health);
    if (diag_due) counters_ = cycle_.controller().counters();
    // With the event path the setpoint write is serialised with the callbacks' writes.
    apply_start_ns = clock_.MonotonicNs();
    if (event_path) commands_.Apply(computed->wheel_command_radps, computed->wheels_enabled, period_s);
  }
  const control::Mode mode = computed->control.mode;
  if (!event_path) {
    apply_start_ns = clock_.MonotonicNs();
    commands_.Apply(computed->wheel_command_radps, computed->wheels_enabled, period_s);
  }
  plant_ns += clock_.MonotonicNs() - apply_start_ns;
  compute_stats_.Add(NsToS(clock_.MonotonicNs() - wake_ns - plant_ns));
  plant_stats_.Add(NsToS(plant_ns));
  const auto& out = cycle_.output();  // only this thread calls Compute/Observe
  sink_.OnObserved(out);
  const bool mode_changed = mode != last_mode_;
  if (mode_changed) LogModeChange(out);
  // State at its rate, and at once on a mode change (operators see stops without
  // waiting for the next slot).
  if (mode_changed || state_slot) sink_.PostState(out);
  if (diag_due) PostDiagnostics(health);
}

void ControlLoop::LogModeChange(const CycleOutput& out) {
  ROVER_LOG_INFO("mode {} -> {}{}{}", control::ModeName(last_mode_), control::ModeName(out.control.mode),
                 *out.control.detail ? ": " : "", out.control.detail);
  last_mode_ = out.control.mode;
}

void ControlLoop::PostDiagnostics(const hw::Health& plant) {
  // Percentiles, formatting and the write happen on the sink's thread.
  const uint64_t cmds = commands_.commands_received();
  LoopDiagnostics& d = diagnostics_;
  d.period_s = period_stats_;
  d.compute_s = compute_stats_;
  d.plant_s = plant_stats_;
  d.counters = counters_;
  d.cycles = cycles_;
  d.missed_deadlines = missed_;
  d.command_rate_hz = static_cast<double>(cmds - commands_at_last_diag_) / NsToS(schedule_.diag_period_ns);
  d.plant = plant;
  d.stamp_ns = clock_.WallNs();
  sink_.PostDiagnostics(d);
  commands_at_last_diag_ = cmds;
  next_diag_ns_ += schedule_.diag_period_ns;
}

void ControlLoop::PostShutdownState() {
  CycleOutput out;
  {
    std::lock_guard<rover::PiMutex> lock(commands_.mutex());
    out = cycle_.output();
  }
  out.wheel_command_radps.setZero();
  out.control.mode = control::Mode::kStopped;
  out.control.detail = "vehicle shutting down";
  out.control.limited.setZero();
  sink_.PostState(out);
}

}  // namespace rover::vehicle
