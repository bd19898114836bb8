#pragma once
// Link health as the operator measures it: state rate, latency, state age,
// LINK LOST / restored events, the operator's own command rate. Pure: every
// call takes the times (monotonic for ages and rates, wall for the latency
// against the vehicle's stamp_ns), so tests drive it with a ManualClock.
#include <cstdint>
#include <deque>
#include <optional>

namespace rover::op {

/// Events counted over a sliding window: rate = events in (now - window, now] / window.
/// It falls to 0 when the events stop (a last-interval estimate would freeze).
class RateMeter {
 public:
  explicit RateMeter(double window_s = 1.0);
  void Add(int64_t mono_ns);
  [[nodiscard]] double RateHz(int64_t now_mono_ns);
  [[nodiscard]] uint64_t total() const { return total_; }

 private:
  void Expire(int64_t now_mono_ns);
  int64_t window_ns_;
  std::deque<int64_t> times_ns_;
  uint64_t total_ = 0;
};

enum class LinkEvent { kNone, kLost, kRestored };

struct LinkSnapshot {
  bool ever_received = false;
  bool lost = false;  ///< true while LINK LOST (after a first state)
  double state_rate_hz = 0.0;
  double state_age_s = -1.0;    ///< now - last state received; -1 = never
  double latency_s = 0.0;       ///< last receive wall time - stamp_ns (includes clock offset)
  double latency_max_s = 0.0;   ///< largest latency since start or the last restore
  double command_age_s = -1.0;  ///< the vehicle's view of our commands (last state)
  uint64_t states_received = 0;
  uint64_t lost_events = 0;
};

class LinkMonitor {
 public:
  LinkMonitor(double lost_timeout_s, double rate_window_s);

  /// A state arrived: receive times and the state's stamp_ns and command_age_s.
  /// Returns kRestored when it ends a LINK LOST period.
  LinkEvent OnState(int64_t receive_mono_ns, int64_t receive_wall_ns, int64_t stamp_ns, double command_age_s);
  /// Checks the timeout at now; returns kLost once when no state came for more
  /// than lost_timeout_s after at least one state was received (before the
  /// first state the link is "waiting", not lost).
  LinkEvent Update(int64_t now_mono_ns);
  [[nodiscard]] LinkSnapshot Snapshot(int64_t now_mono_ns);
  [[nodiscard]] bool lost() const { return lost_; }
  [[nodiscard]] bool ever_received() const { return last_mono_ns_.has_value(); }

 private:
  int64_t timeout_ns_;
  RateMeter rate_;
  std::optional<int64_t> last_mono_ns_;
  bool lost_ = false;
  double latency_s_ = 0.0;
  double latency_max_s_ = 0.0;
  double command_age_s_ = -1.0;
  uint64_t lost_events_ = 0;
};

}  // namespace rover::op
