#include "rover/operator/commands.hpp"

#include <algorithm>
#include <cmath>

namespace rover::op {

uint64_t InitialSeq(int64_t start_wall_ns) {
  return start_wall_ns > 0 ? static_cast<uint64_t>(start_wall_ns / 1000) : 0;
}

CommandSequencer::CommandSequencer(int64_t start_wall_ns) : seq_(InitialSeq(start_wall_ns)) {}

OutgoingCommand CommandSequencer::Next(const input::Command& command, int64_t wall_ns) {
  OutgoingCommand out;
  out.seq = ++seq_;
  // A wall clock stepped backwards must not make a stamp older than the last:
  // the vehicle compares stamps with its stop time.
  out.stamp_ns = std::max(wall_ns, last_stamp_ns_);
  last_stamp_ns_ = out.stamp_ns;
  out.enable = command.enable;
  if (command.enable && !command.twist.allFinite()) {
    ++nonfinite_;
    out.enable = false;
  }
  if (out.enable) out.twist = command.twist;
  ++sent_;
  return out;
}

EstopSequencer::EstopSequencer(int64_t start_wall_ns, double heartbeat_period_s)
    : seq_(InitialSeq(start_wall_ns)),
      period_ns_(std::max<int64_t>(1, static_cast<int64_t>(heartbeat_period_s * 1e9))) {}

OutgoingEstop EstopSequencer::Make(bool engaged, int64_t wall_ns, int64_t mono_ns, std::string reason) {
  OutgoingEstop e;
  e.seq = ++seq_;
  // A clear must be stamped after the engage it releases (the vehicle checks).
  e.stamp_ns = current_ ? std::max(wall_ns, current_->stamp_ns + 1) : wall_ns;
  e.engaged = engaged;
  e.reason = std::move(reason);
  current_ = e;
  next_heartbeat_ns_ = mono_ns + period_ns_;
  return e;
}

OutgoingEstop EstopSequencer::Engage(int64_t wall_ns, int64_t mono_ns, std::string reason) {
  return Make(true, wall_ns, mono_ns, std::move(reason));
}

OutgoingEstop EstopSequencer::Clear(int64_t wall_ns, int64_t mono_ns, std::string reason) {
  return Make(false, wall_ns, mono_ns, std::move(reason));
}

std::optional<OutgoingEstop> EstopSequencer::Heartbeat(int64_t mono_ns) {
  if (!current_ || mono_ns < next_heartbeat_ns_) return std::nullopt;
  next_heartbeat_ns_ += period_ns_;
  if (next_heartbeat_ns_ <= mono_ns) next_heartbeat_ns_ = mono_ns + period_ns_;
  return current_;
}

PeriodicDeadline::PeriodicDeadline(int64_t start_ns, int64_t period_ns)
    : period_ns_(std::max<int64_t>(1, period_ns)), next_ns_(start_ns + period_ns_) {}

void PeriodicDeadline::Advance(int64_t now_ns) {
  next_ns_ += period_ns_;
  if (now_ns > next_ns_) {
    missed_ += static_cast<uint64_t>((now_ns - next_ns_) / period_ns_ + 1);
    next_ns_ = now_ns + period_ns_;
  }
}

}  // namespace rover::op
