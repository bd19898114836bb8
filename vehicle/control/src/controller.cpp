#include "rover/control/controller.hpp"

#include <cmath>

#include "rover/common/log.hpp"

namespace rover::control {

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kStarting: return "STARTING";
    case Mode::kDriving: return "DRIVING";
    case Mode::kStopped: return "STOPPED";
    case Mode::kStoppedNoCommand: return "STOPPED_NO_COMMAND";
    case Mode::kEstop: return "ESTOP";
    case Mode::kDegraded: return "DEGRADED";
  }
  return "UNKNOWN";
}

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kAccepted: return "accepted";
    case Verdict::kClamped: return "clamped";
    case Verdict::kNonFinite: return "non-finite";
    case Verdict::kStale: return "stale";
    case Verdict::kOldSeq: return "old-seq";
    case Verdict::kOtherVehicle: return "other-vehicle";
  }
  return "unknown";
}

const char* SourceName(Source source) {
  switch (source) {
    case Source::kNone: return "";
    case Source::kRoverCmd: return "rover/cmd";
    case Source::kCmdVel: return "cmd_vel";
  }
  return "";
}

namespace {
bool AllFinite(const Twist& t) { return t.allFinite(); }

// Bounded bookkeeping: a vehicle talks to a handful of operators; if something
// floods it with operator ids, forget them rather than grow without bound.
constexpr std::size_t kMaxOperators = 64;
}  // namespace

Controller::Controller(ControllerConfig config, const Clock& clock)
    : config_(std::move(config)), clock_(clock) {}

bool Controller::Active(const SourceState& s, double timeout_s, int64_t now_ns) const {
  return s.has_sample && static_cast<double>(now_ns - s.arrival_mono_ns) <= timeout_s * 1e9;
}

void Controller::Latch(int64_t now_wall_ns) {
  latched_ = true;
  latch_wall_ns_ = now_wall_ns;
}

Verdict Controller::OnCommand(const BodyTwistCommand& command) {
  if (command.vehicle_id != config_.vehicle_id) {
    ++counters_.other_vehicle;
    return Verdict::kOtherVehicle;
  }
  if (last_seq_by_operator_.size() >= kMaxOperators &&
      last_seq_by_operator_.count(command.operator_id) == 0) {
    last_seq_by_operator_.clear();
  }
  auto [it, inserted] = last_seq_by_operator_.try_emplace(command.operator_id, 0);
  if (!inserted && command.seq <= it->second) {
    ++counters_.old_seq;
    return Verdict::kOldSeq;
  }
  it->second = command.seq;

  const int64_t now_mono = clock_.MonotonicNs();
  const int64_t now_wall = clock_.WallNs();
  auto stop_source = [&](const char* reason) {
    rover_cmd_.has_sample = true;
    rover_cmd_.arrival_mono_ns = now_mono;
    rover_cmd_.arrival_wall_ns = now_wall;
    rover_cmd_.stamp_ns = command.stamp_ns;
    rover_cmd_.twist.setZero();
    rover_cmd_.enable = false;
    rover_cmd_.stop_reason = reason;
  };
  if (!AllFinite(command.twist)) {
    ++counters_.nonfinite;
    stop_source("rejected a non-finite (NaN/Inf) command");
    return Verdict::kNonFinite;
  }
  const double age_s = NsToS(now_wall - command.stamp_ns);
  if (age_s > config_.max_stamp_age_s || -age_s > config_.max_stamp_future_s) {
    ++counters_.stale;
    stop_source(age_s > 0 ? "rejected a stale command (stamp too old)"
                          : "rejected a command stamped in the future");
    // The clocks of operator and vehicle disagree, or the link delays: the field
    // engineer's first question, so the numbers go to the debug log.
    ROVER_LOG_DEBUG("rover_cmd seq {} from '{}': stamp {:.3f} s {} (limits {} s old, {} s ahead)",
                    command.seq, command.operator_id, std::abs(age_s), age_s > 0 ? "old" : "ahead",
                    config_.max_stamp_age_s, config_.max_stamp_future_s);
    return Verdict::kStale;
  }

  ++counters_.accepted;
  const bool clamped = ClampToLimits(command.twist, config_.limits).clamped;
  if (clamped) ++counters_.clamped;
  rover_cmd_.has_sample = true;
  rover_cmd_.arrival_mono_ns = now_mono;
  rover_cmd_.arrival_wall_ns = now_wall;
  rover_cmd_.stamp_ns = command.stamp_ns;
  rover_cmd_.twist = command.twist;
  rover_cmd_.enable = command.enable;
  rover_cmd_.assist_override = command.assist_override;
  rover_cmd_.stop_reason = command.enable ? "" : "operator sent enable = false";
  // A latched stop is left only by a command produced after the stop event.
  if (latched_ && command.enable && command.stamp_ns > latch_wall_ns_) latched_ = false;
  last_accepted_seq_ = command.seq;
  last_accept_mono_ns_ = now_mono;
  ever_commanded_ = true;
  return clamped ? Verdict::kClamped : Verdict::kAccepted;
}

Verdict Controller::OnCmdVel(const CmdVel& command) {
  const int64_t now_mono = clock_.MonotonicNs();
  const int64_t now_wall = clock_.WallNs();
  cmd_vel_.has_sample = true;
  cmd_vel_.arrival_mono_ns = now_mono;
  cmd_vel_.arrival_wall_ns = now_wall;
  cmd_vel_.stamp_ns = now_wall;
  if (!AllFinite(command.twist)) {
    ++counters_.nonfinite;
    cmd_vel_.twist.setZero();
    cmd_vel_.enable = false;
    cmd_vel_.stop_reason = "rejected a non-finite (NaN/Inf) cmd_vel";
    return Verdict::kNonFinite;
  }
  if (command.stamped) {
    const double age_s = NsToS(now_wall - command.stamp_ns);
    if (age_s > config_.cmd_vel_timeout_s || -age_s > config_.max_stamp_future_s) {
      ++counters_.stale;
      ++counters_.stale_cmd_vel;
      cmd_vel_.twist.setZero();
      cmd_vel_.enable = false;
      cmd_vel_.stop_reason =
          age_s > 0 ? "rejected a stale cmd_vel (stamp too old)" : "rejected a cmd_vel stamped in the future";
      return Verdict::kStale;
    }
  }
  ++counters_.accepted;
  const bool clamped = ClampToLimits(command.twist, config_.limits).clamped;
  if (clamped) ++counters_.clamped;
  cmd_vel_.twist = command.twist;
  cmd_vel_.enable = true;  // a ROS twist is always "drive"
  cmd_vel_.stop_reason = "";
  // cmd_vel samples are fresh by arrival: one that arrives after a watchdog stop
  // re-arms (as with twist_mux); an e-stop clear needs rt/rover/cmd (see header).
  if (latched_ && !latch_needs_rover_cmd_ && now_wall > latch_wall_ns_) latched_ = false;
  last_accept_mono_ns_ = now_mono;
  ever_commanded_ = true;
  return clamped ? Verdict::kClamped : Verdict::kAccepted;
}

bool Controller::OnEmergencyStop(const EmergencyStop& message) {
  if (message.vehicle_id != config_.vehicle_id) return false;
  if (last_estop_seq_by_operator_.size() >= kMaxOperators &&
      last_estop_seq_by_operator_.count(message.operator_id) == 0) {
    last_estop_seq_by_operator_.clear();
  }
  auto [it, inserted] = last_estop_seq_by_operator_.try_emplace(message.operator_id, 0);
  // Heartbeats re-send the same sample (same seq): nothing new.
  if (!inserted && message.seq <= it->second) return false;
  it->second = message.seq;

  if (message.engaged) {
    // Always honoured, however old: stopping is never the wrong answer.
    const bool changed = !estop_;
    if (changed) ++counters_.estop_events;
    estop_ = true;
    estop_stamp_ns_ = std::max(estop_stamp_ns_, message.stamp_ns);
    limited_.setZero();
    return changed;
  }
  if (!estop_) return false;
  const int64_t now_wall = clock_.WallNs();
  const double age_s = NsToS(now_wall - message.stamp_ns);
  // A clear must be newer than the engage it releases, and fresh (no replays).
  if (message.stamp_ns <= estop_stamp_ns_ || age_s > config_.max_stamp_age_s ||
      -age_s > config_.max_stamp_future_s) {
    return false;
  }
  estop_ = false;
  Latch(now_wall);
  latch_needs_rover_cmd_ = true;
  return true;
}

ControlOutput Controller::Step(double dt_s, bool singular, bool uncertain) {
  ControlOutput out;
  const int64_t now_mono = clock_.MonotonicNs();
  out.command_age_s = last_accept_mono_ns_ < 0 ? -1.0 : NsToS(now_mono - last_accept_mono_ns_);
  out.last_command_seq = last_accepted_seq_;
  out.estop_latched = estop_;

  if (estop_) {
    limited_.setZero();
    out.mode = Mode::kEstop;
    out.detail = "emergency stop latched: clear it explicitly";
    out.zero_now = true;
    return out;
  }

  const bool rc_active = Active(rover_cmd_, config_.cmd_timeout_s, now_mono);
  const bool cv_active = Active(cmd_vel_, config_.cmd_vel_timeout_s, now_mono);
  const SourceState* selected = nullptr;
  Source source = Source::kNone;
  if (rc_active && (!cv_active || config_.rover_cmd_priority >= config_.cmd_vel_priority)) {
    selected = &rover_cmd_;
    source = Source::kRoverCmd;
  } else if (cv_active) {
    selected = &cmd_vel_;
    source = Source::kCmdVel;
  }
  out.source = source;

  if (singular || uncertain) {
    last_singular_mono_ns_ = now_mono;
    degraded_by_uncertainty_ = !singular;
  }
  const bool degraded =
      last_singular_mono_ns_ >= 0 && NsToS(now_mono - last_singular_mono_ns_) < config_.degraded_hold_s;
  TwistLimits limits = config_.limits;
  if (degraded) {
    const double scale =
        degraded_by_uncertainty_ ? config_.uncertain_limit_scale : config_.degraded_limit_scale;
    for (auto& axis : limits.axes) axis.max_abs *= scale;
  }

  Twist target = Twist::Zero();
  bool stopping = true;
  if (selected == nullptr) {
    if (ever_commanded_ && !watchdog_tripped_) {
      watchdog_tripped_ = true;
      ++counters_.watchdog_trips;
      Latch(clock_.WallNs());
      latch_needs_rover_cmd_ = false;
      ROVER_LOG_DEBUG(
          "watchdog: no valid command for {} s (rover_cmd timeout {} s, cmd_vel {} s): "
          "stop latched until a fresh enabled command",
          last_accept_mono_ns_ < 0 ? -1.0 : NsToS(now_mono - last_accept_mono_ns_), config_.cmd_timeout_s,
          config_.cmd_vel_timeout_s);
    }
    out.mode = ever_commanded_ ? Mode::kStoppedNoCommand : Mode::kStarting;
    out.detail = ever_commanded_ ? "no valid command within cmd_timeout" : "no command yet";
  } else {
    watchdog_tripped_ = false;
    out.commanded = selected->twist;
    if (latched_) {
      out.mode = Mode::kStopped;
      out.detail = "stopped: waiting for a fresh enabled command";
    } else if (!selected->enable) {
      out.mode = Mode::kStopped;
      out.detail = selected->stop_reason;
    } else {
      target = ClampToLimits(selected->twist, limits).twist;
      stopping = false;
      out.mode = degraded ? Mode::kDegraded : Mode::kDriving;
      out.detail = !degraded                  ? ""
                   : degraded_by_uncertainty_ ? "configuration estimate uncertain: limits scaled down"
                                              : "near a singular configuration: limits scaled down";
      // Speed assistance caps forward speed only (the prediction looks forward); the
      // rate limits then brake to it as to any lower command.
      const double vx_max = assist_vx_max_mps_.load(std::memory_order_acquire);
      const bool overridden = selected == &rover_cmd_ && selected->assist_override;
      if (!overridden && target[model::kVx] > vx_max) {
        target[model::kVx] = std::max(0.0, vx_max);
        out.mode = Mode::kDegraded;
        out.detail = assist_reason_.load(std::memory_order_relaxed);
      }
    }
  }
  limited_ = RateLimit(limited_, target, dt_s, limits, stopping);
  out.limited = limited_;
  return out;
}

}  // namespace rover::control
