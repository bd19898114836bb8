#pragma once
// Clocks are an interface so that the control loop, the watchdog and the
// validators can be tested with an injected clock (no sleeps in unit tests).
#include <cstdint>

namespace rover {

/// Nanoseconds on the two time bases the stack uses:
/// - monotonic: for deadlines, timeouts and ages within one process;
/// - wall (Unix epoch, UTC): for stamp_ns on the wire, comparable across hosts
///   only as well as their clocks are synchronised.
class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual int64_t MonotonicNs() const = 0;
  [[nodiscard]] virtual int64_t WallNs() const = 0;
};

/// The operating system's clocks (CLOCK_MONOTONIC, CLOCK_REALTIME).
class SystemClock final : public Clock {
 public:
  [[nodiscard]] int64_t MonotonicNs() const override;
  [[nodiscard]] int64_t WallNs() const override;
  /// A process-wide instance.
  static const SystemClock& Instance();
};

/// A clock that only moves when told to; wall = monotonic + a fixed offset.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(int64_t start_monotonic_ns = 1'000'000'000,
                       int64_t wall_offset_ns = 1'700'000'000'000'000'000)
      : now_ns_(start_monotonic_ns), wall_offset_ns_(wall_offset_ns) {}
  [[nodiscard]] int64_t MonotonicNs() const override { return now_ns_; }
  [[nodiscard]] int64_t WallNs() const override { return now_ns_ + wall_offset_ns_; }
  void AdvanceNs(int64_t dt_ns) { now_ns_ += dt_ns; }
  void AdvanceS(double dt_s) { now_ns_ += static_cast<int64_t>(dt_s * 1e9); }
  void SetMonotonicNs(int64_t t_ns) { now_ns_ = t_ns; }

 private:
  int64_t now_ns_;
  int64_t wall_offset_ns_;
};

/// Sleeps until an absolute CLOCK_MONOTONIC time (clock_nanosleep TIMER_ABSTIME),
/// so a periodic loop does not accumulate drift. Returns early on a signal.
void SleepUntilMonotonicNs(int64_t deadline_ns);

/// The same, but sleeps only until `spin_ns` before the deadline and busy-waits the
/// rest: the thread is already running (no timer slack, no wake-up from an idle CPU
/// state) when the deadline comes, for the price of spin_ns of CPU per call.
void SleepUntilMonotonicNs(int64_t deadline_ns, int64_t spin_ns);

/// CPU time (user + system) this process has used so far [s].
double ProcessCpuSeconds();

constexpr double NsToS(int64_t ns) { return static_cast<double>(ns) * 1e-9; }
constexpr int64_t SToNs(double s) { return static_cast<int64_t>(s * 1e9); }

}  // namespace rover
