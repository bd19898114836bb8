#pragma once
// Link health as the operator measures it: state rate, round trip, one-way latency
// and clock offset, state loss, state age, LINK LOST / restored events, the
// operator's own command rate. Pure: every call takes the times (monotonic for ages
// and rates, wall for the latency against the vehicle's stamp_ns), so tests drive it
// with a ManualClock.
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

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

/// One round trip through the vehicle, NTP's four times: t1 we stamped a command, t2
/// the vehicle accepted it, t3 the vehicle stamped a state naming it, t4 we received
/// that state. t1 and t4 on our wall clock, t2 and t3 on the vehicle's.
struct RoundTrip {
  int64_t t1_ns = 0;
  int64_t t2_ns = 0;
  int64_t t3_ns = 0;
  int64_t t4_ns = 0;
  [[nodiscard]] int64_t RttNs() const { return (t4_ns - t1_ns) - (t3_ns - t2_ns); }
  /// The vehicle's clock minus ours, if both directions took as long.
  [[nodiscard]] int64_t OffsetNs() const { return ((t2_ns - t1_ns) + (t3_ns - t4_ns)) / 2; }
};

/// The vehicle's clock offset from the round trips of a sliding window: the offset of
/// the window's quickest round trip, whose two directions can differ least (NTP's
/// clock filter). Its error is at most half that round trip's asymmetry.
class ClockOffsetEstimator {
 public:
  explicit ClockOffsetEstimator(double window_s = 10.0);
  void Add(const RoundTrip& trip);
  [[nodiscard]] bool valid() const { return !trips_.empty(); }
  /// The vehicle's clock minus ours [s]; 0 before the first round trip.
  [[nodiscard]] double OffsetS() const;
  /// Round trips in the window: the median and the quickest [s]; 0 before the first.
  [[nodiscard]] double MedianRttS() const;
  [[nodiscard]] double MinRttS() const;
  /// The median one-way latency of the window's states (t4 - t3 + the offset) [s].
  [[nodiscard]] double MedianStateLatencyS() const;

 private:
  int64_t window_ns_;
  std::deque<RoundTrip> trips_;  // by t4, oldest first
};

/// State loss from seq gaps over a sliding window of received seqs. The stride between
/// consecutive states is the smallest step seen in the window (1 on rt/rover/state, N
/// on rt/rover/state/decimated), so a decimated stream is not counted as loss.
class SeqLossMeter {
 public:
  explicit SeqLossMeter(double window_s = 10.0);
  void Add(int64_t mono_ns, uint64_t seq);
  /// Lost share of the states the window should hold (0..1); 0 with fewer than two.
  [[nodiscard]] double LossShare(int64_t now_mono_ns);
  [[nodiscard]] uint64_t stride() const { return stride_; }

 private:
  int64_t window_ns_;
  std::deque<std::pair<int64_t, uint64_t>> seqs_;  // (receive time, seq), oldest first
  uint64_t stride_ = 0;                            // 0 = unknown
};

/// What a state says about the link besides its arrival.
struct StateLinkStamps {
  int64_t stamp_ns = 0;           ///< vehicle clock: when the state was produced
  uint64_t seq = 0;               ///< the state's seq
  double command_age_s = -1.0;    ///< vehicle: since it accepted last_command_seq (-1 never)
  uint64_t last_command_seq = 0;  ///< the newest command the vehicle accepted
};

enum class LinkEvent { kNone, kLost, kRestored };

struct LinkSnapshot {
  bool ever_received = false;
  bool lost = false;  ///< true while LINK LOST (after a first state)
  double state_rate_hz = 0.0;
  double state_age_s = -1.0;  ///< now - last state received; -1 = never
  /// One-way latency of the last state: receive time - stamp_ns + the clock offset once
  /// a round trip estimated it (clock_synced), else with the offset in it.
  double latency_s = 0.0;
  double latency_max_s = 0.0;     ///< largest latency since start or the last restore
  double latency_median_s = 0.0;  ///< median one-way latency of the window (clock_synced)
  bool clock_synced = false;      ///< a round trip gave the clock offset
  double clock_offset_s = 0.0;    ///< the vehicle's clock minus ours
  double rtt_s = 0.0;             ///< median round trip of the window (command -> state)
  double rtt_min_s = 0.0;
  /// Age of the newest state's content, on our clock: now - its stamp + the offset
  /// (the latency plus the time since it arrived); -1 = never.
  double newest_state_age_s = -1.0;
  double state_loss = 0.0;      ///< lost share of states, from seq gaps (0..1)
  uint64_t state_stride = 0;    ///< seq step of the stream (1 full, N decimated; 0 unknown)
  double command_age_s = -1.0;  ///< the vehicle's view of our commands (last state)
  uint64_t states_received = 0;
  uint64_t lost_events = 0;
};

/// One line for the log: "RTT 301 ms (min 244), one-way 152 ms, clock offset +0.4 ms,
/// state loss 5.1 % at 10.0 Hz, newest state 160 ms old" (or what is known so far).
[[nodiscard]] std::string FormatLinkSummary(const LinkSnapshot& link);

class LinkMonitor {
 public:
  /// `stats_window_s`: the round trips and seqs the offset, RTT and loss come from.
  LinkMonitor(double lost_timeout_s, double rate_window_s, double stats_window_s = 10.0);

  /// We stamped a command (its seq and stamp_ns): a state that names it as its
  /// last_command_seq closes a round trip.
  void OnCommandSent(uint64_t seq, int64_t stamp_ns);
  /// A state arrived: receive times and what it says about the link.
  /// Returns kRestored when it ends a LINK LOST period.
  LinkEvent OnState(int64_t receive_mono_ns, int64_t receive_wall_ns, const StateLinkStamps& state);
  /// Checks the timeout at now; returns kLost once when no state came for more
  /// than lost_timeout_s after at least one state was received (before the
  /// first state the link is "waiting", not lost).
  LinkEvent Update(int64_t now_mono_ns);
  /// `now_wall_ns` (0 = unknown) gives newest_state_age_s.
  [[nodiscard]] LinkSnapshot Snapshot(int64_t now_mono_ns, int64_t now_wall_ns = 0);
  [[nodiscard]] bool lost() const { return lost_; }
  [[nodiscard]] bool ever_received() const { return last_mono_ns_.has_value(); }

 private:
  int64_t timeout_ns_;
  RateMeter rate_;
  std::optional<int64_t> last_mono_ns_;
  int64_t last_stamp_ns_ = 0;
  bool lost_ = false;
  // Commands we sent, by seq modulo the ring's size: a state names one at most a
  // command timeout old, far fewer than the ring holds at any command rate.
  std::array<std::pair<uint64_t, int64_t>, 256> sent_{};
  ClockOffsetEstimator offset_;
  SeqLossMeter loss_;
  double latency_s_ = 0.0;
  double latency_max_s_ = 0.0;
  double command_age_s_ = -1.0;
  uint64_t lost_events_ = 0;
};

}  // namespace rover::op
