#pragma once
// The vehicle's command handling: validation, arbitration between command sources,
// limits, the watchdog and the e-stop latch. Pure (no DDS, injected clock); the
// vehicle app feeds it samples and calls Step() once per control cycle. Not
// thread-safe: the app serialises calls (one mutex).
//
// Rules (docs/CONTROL.md explains them for operators):
// - Validation of rt/rover/cmd: wrong vehicle_id -> ignored; seq not newer than the
//   last accepted seq of that operator_id -> ignored; NaN/Inf -> rejected and the
//   source commands zero (stop); stamp older than max_stamp_age or further in the
//   future than max_stamp_future -> stale: rejected and the source commands zero;
//   out-of-range -> clamped to the limits and reported.
// - rt/cmd_vel (ROS Twist) has no id, stamp or seq: freshness is by arrival only.
//   As a TwistStamped, a stamp older than cmd_vel_timeout or further in the future
//   than max_stamp_future -> stale: rejected, counted, and the source commands zero.
// - Arbitration (twist_mux-like): each source has a priority and a timeout; the
//   highest-priority source whose last valid sample is younger than its timeout
//   drives. Defaults: rover/cmd 100 (timeout cmd_timeout), cmd_vel 10.
// - Watchdog: no active source -> ramp to zero at the stop deceleration, mode
//   STOPPED_NO_COMMAND, latched.
// - E-stop: engaged -> zero at once, mode ESTOP, latched; only an explicit clear
//   (engaged = false with a newer seq/stamp than the engage) releases it, and then
//   the vehicle stays STOPPED.
// - Latched stops (watchdog, e-stop clear) are left only by a fresh enabled
//   command: rt/rover/cmd with enable and a stamp later than the stop event, or a
//   cmd_vel sample that arrives after the stop event. A replayed or old-stamped
//   sample never restarts the vehicle.
#include <cstdint>
#include <atomic>
#include <limits>
#include <map>
#include <string>

#include "rover/common/clock.hpp"
#include "rover/control/command.hpp"
#include "rover/control/limits.hpp"

namespace rover::control {

enum class Mode { kStarting, kDriving, kStopped, kStoppedNoCommand, kEstop, kDegraded };
[[nodiscard]] const char* ModeName(Mode mode);

enum class Verdict {
  kAccepted,
  kClamped,       ///< accepted, some axis clamped to its limit
  kNonFinite,     ///< rejected: NaN/Inf (source commands zero)
  kStale,         ///< rejected: stamp too old or in the future (source commands zero)
  kOldSeq,        ///< ignored: seq not newer than the last accepted
  kOtherVehicle,  ///< ignored: addressed to another vehicle_id
};
[[nodiscard]] const char* VerdictName(Verdict verdict);

enum class Source { kNone, kRoverCmd, kCmdVel };
[[nodiscard]] const char* SourceName(Source source);

struct ControllerConfig {
  std::string vehicle_id = "rover1";
  double cmd_timeout_s = 0.25;      ///< rt/rover/cmd: no valid sample this long -> stop
  double cmd_vel_timeout_s = 0.25;  ///< rt/cmd_vel
  double max_stamp_age_s = 0.5;     ///< at arrival; older -> stale
  double max_stamp_future_s = 0.5;  ///< clock skew tolerance; further ahead -> stale
  int rover_cmd_priority = 100;
  int cmd_vel_priority = 10;
  TwistLimits limits;
  /// Near a singular configuration the vehicle keeps driving with every velocity
  /// limit scaled by this factor (degraded mode).
  double degraded_limit_scale = 0.3;
  /// Degraded mode lasts until the configuration has been regular this long [s]: the
  /// model's singular flag flickers near the boundary (climbing a step, many times a
  /// second), and the mode, the limits and the operator's banner should not.
  double degraded_hold_s = 0.3;
  /// On an uncertain configuration estimate (Step's `uncertain`) the velocity limits
  /// are scaled by this factor instead (docs/CONTROL.md "Degraded mode on an uncertain
  /// estimate"): the singular scale leaves 0.3 m/s, the speed the rover usually drives;
  /// this one 0.25 m/s.
  double uncertain_limit_scale = 0.25;
};

struct Counters {
  uint64_t accepted = 0;
  uint64_t clamped = 0;
  uint64_t nonfinite = 0;
  uint64_t stale = 0;
  uint64_t old_seq = 0;
  uint64_t other_vehicle = 0;
  uint64_t estop_events = 0;
  uint64_t watchdog_trips = 0;
  uint64_t stale_cmd_vel = 0;  ///< stamped cmd_vel rejected as stale (also in `stale`)
};

struct ControlOutput {
  Mode mode = Mode::kStarting;
  const char* detail = "";          ///< static text: why this mode
  Twist commanded = Twist::Zero();  ///< selected source's twist (validated, unclamped)
  Twist limited = Twist::Zero();    ///< after clamp and rate limits (operator terms: the vehicle
                                    ///< lays forward onto the central ground for the model)
  bool zero_now = false;            ///< e-stop: wheel rates to zero this cycle, no ramp
  Source source = Source::kNone;
  double command_age_s = -1.0;  ///< since the last accepted command; -1 = never
  uint64_t last_command_seq = 0;
  bool estop_latched = false;
};

class Controller {
 public:
  Controller(ControllerConfig config, const Clock& clock);

  Verdict OnCommand(const BodyTwistCommand& command);
  Verdict OnCmdVel(const CmdVel& command);
  /// Returns true when the message changed the e-stop state.
  bool OnEmergencyStop(const EmergencyStop& message);

  /// One control cycle of length dt_s. `singular` comes from the model (last cycle).
  /// `uncertain`: the configuration estimate is uncertain beyond the vehicle's
  /// threshold (with hysteresis, the vehicle's); it degrades the limits like `singular`.
  ControlOutput Step(double dt_s, bool singular, bool uncertain = false);
  /// The vehicle's speed assistance (docs/ASSIST.md "Speed assistance"): forward speed
  /// at most vx_max_mps [m/s] (infinity: none) for every command that does not
  /// override it; `reason` (static text) is the detail of the degraded mode it drives
  /// in. Any thread: the state thread sets it while the loop steps.
  void SetAssistSpeedLimit(double vx_max_mps, const char* reason) {
    assist_reason_.store(reason, std::memory_order_relaxed);
    assist_vx_max_mps_.store(vx_max_mps, std::memory_order_release);
  }
  [[nodiscard]] double assist_speed_limit_mps() const {
    return assist_vx_max_mps_.load(std::memory_order_acquire);
  }

  /// The wheels could not move this cycle (no estimate yet, a plant fault): the ramp
  /// starts again from rest, so that motion, once allowed, keeps the acceleration limits.
  void HoldAtRest() { limited_.setZero(); }

  [[nodiscard]] const Counters& counters() const { return counters_; }
  [[nodiscard]] const ControllerConfig& config() const { return config_; }

 private:
  struct SourceState {
    bool has_sample = false;
    int64_t arrival_mono_ns = 0;
    int64_t arrival_wall_ns = 0;
    int64_t stamp_ns = 0;  // sender stamp (rover/cmd), arrival wall time (cmd_vel)
    Twist twist = Twist::Zero();
    bool enable = false;
    bool assist_override = false;  // rover/cmd only: the speed assistance does not limit it
    const char* stop_reason = "";  // why enable is false
  };

  bool Active(const SourceState& s, double timeout_s, int64_t now_ns) const;
  void Latch(int64_t now_wall_ns);

  ControllerConfig config_;
  const Clock& clock_;
  std::atomic<double> assist_vx_max_mps_{std::numeric_limits<double>::infinity()};
  std::atomic<const char*> assist_reason_{""};
  SourceState rover_cmd_;
  SourceState cmd_vel_;
  std::map<std::string, uint64_t> last_seq_by_operator_;
  std::map<std::string, uint64_t> last_estop_seq_by_operator_;
  uint64_t last_accepted_seq_ = 0;
  int64_t last_accept_mono_ns_ = -1;
  int64_t last_singular_mono_ns_ = -1;
  bool degraded_by_uncertainty_ = false;  ///< the last trigger was the estimate, not B
  Source last_source_ = Source::kNone;
  bool ever_commanded_ = false;
  bool latched_ = false;                // watchdog or e-stop clear: waiting for a fresh enable
  bool latch_needs_rover_cmd_ = false;  // e-stop clears need rt/rover/cmd to re-arm
  int64_t latch_wall_ns_ = 0;
  bool estop_ = false;
  int64_t estop_stamp_ns_ = 0;
  bool watchdog_tripped_ = false;
  Twist limited_ = Twist::Zero();
  Counters counters_;
};

}  // namespace rover::control
