#pragma once
// The sequence-number and stamp rules of what the operator sends, pure so they
// are testable with an injected clock.
//
// rt/rover/cmd: the vehicle ignores a BodyTwistCommand whose seq is not newer
// than the last one it accepted from the same operator_id, and after a
// watchdog stop or an e-stop clear it restarts only on an enabled command
// stamped after the stop. So seq starts at the wall clock in microseconds when
// the operator starts (a restarted operator is always newer than its previous
// run) and increases by one per command; stamp_ns is the wall clock when the
// command was produced, never earlier than the previous one.
//
// rt/rover/estop (transient local): a new engage or clear is a new sample with
// a new seq and a fresh stamp; heartbeats re-send the SAME sample (same seq and
// stamp), so the vehicle does not take them for new clear requests.
#include <cstdint>
#include <optional>
#include <string>

#include "rover/input/command.hpp"

namespace rover::op {

/// One BodyTwistCommand's content (the app copies it into the IDL type).
struct OutgoingCommand {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;  ///< wall clock [ns since epoch]
  bool enable = false;
  model::Twist twist;  ///< zero whenever enable is false
  /// The vehicle's speed assistance does not limit it (docs/ASSIST.md).
  bool assist_override = false;
};

/// seq before the first command: the wall clock in microseconds.
[[nodiscard]] uint64_t InitialSeq(int64_t start_wall_ns);

class CommandSequencer {
 public:
  explicit CommandSequencer(int64_t start_wall_ns);
  /// The next command to publish at wall time wall_ns. A disabled command is
  /// sent with a zero twist; a non-finite twist is never sent (it becomes a
  /// disabled zero command and nonfinite_dropped() counts it).
  OutgoingCommand Next(const input::Command& command, int64_t wall_ns);
  [[nodiscard]] uint64_t last_seq() const { return seq_; }
  [[nodiscard]] uint64_t sent() const { return sent_; }
  [[nodiscard]] uint64_t nonfinite_dropped() const { return nonfinite_; }

 private:
  uint64_t seq_;
  int64_t last_stamp_ns_ = 0;
  uint64_t sent_ = 0;
  uint64_t nonfinite_ = 0;
};

/// One EmergencyStop's content.
struct OutgoingEstop {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  bool engaged = false;
  std::string reason;
};

class EstopSequencer {
 public:
  EstopSequencer(int64_t start_wall_ns, double heartbeat_period_s);
  /// A new engage / clear sample: new seq, stamp = wall_ns (strictly after the
  /// previous one). mono_ns starts the heartbeat period.
  OutgoingEstop Engage(int64_t wall_ns, int64_t mono_ns, std::string reason);
  OutgoingEstop Clear(int64_t wall_ns, int64_t mono_ns, std::string reason);
  /// The current sample again (same seq, same stamp) when a heartbeat is due at
  /// mono_ns; empty when none is due or nothing was ever sent.
  [[nodiscard]] std::optional<OutgoingEstop> Heartbeat(int64_t mono_ns);
  [[nodiscard]] const std::optional<OutgoingEstop>& current() const { return current_; }

 private:
  OutgoingEstop Make(bool engaged, int64_t wall_ns, int64_t mono_ns, std::string reason);
  uint64_t seq_;
  int64_t period_ns_;
  int64_t next_heartbeat_ns_ = 0;
  std::optional<OutgoingEstop> current_;
};

/// Absolute-deadline period (no drift): Next() advances by one period; after
/// an overrun of whole periods it re-anchors at now + period instead of
/// bursting to catch up, and counts the missed deadlines.
class PeriodicDeadline {
 public:
  PeriodicDeadline(int64_t start_ns, int64_t period_ns);
  [[nodiscard]] int64_t deadline_ns() const { return next_ns_; }
  /// Call after the work of one period finished at now_ns.
  void Advance(int64_t now_ns);
  [[nodiscard]] uint64_t missed() const { return missed_; }

 private:
  int64_t period_ns_;
  int64_t next_ns_;
  uint64_t missed_ = 0;
};

}  // namespace rover::op
