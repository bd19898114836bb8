#pragma once
// The fate of each packet on an emulated link (docs/LINKS.md): lost with the profile's
// probability, or released after delay + jitter, never ahead of the packet before it:
//   release = max(previous release, arrival + delay + u),  u uniform in [-jitter, +jitter],
// so that release - arrival stays within [delay - jitter, delay + jitter] and the order
// of arrival is kept. While the link is cut every packet is dropped, those in flight
// too. Seeded (std::mt19937_64, the same draws on every standard library); the caller
// gives the times, so this is pure and the program only carries out its decisions.
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <vector>

#include "link_profile.hpp"

namespace rover::link {

using Clock = std::chrono::steady_clock;
using TimePoint = Clock::time_point;

enum class Fate {
  kQueued,  ///< in flight: TakeDue returns it at its release time
  kLost,    ///< dropped by the profile's loss
  kCut,     ///< dropped: the link is cut
};

struct InFlight {
  std::uint32_t id = 0;  ///< the caller's packet id
  TimePoint arrival;
  TimePoint release;
};

struct LinkCounters {
  std::uint64_t passed = 0;          ///< released by TakeDue
  std::uint64_t lost = 0;            ///< dropped by the loss
  std::uint64_t cut = 0;             ///< dropped while cut (on arrival or in flight)
  std::chrono::nanoseconds delay{};  ///< the sum of release - arrival over the passed
  [[nodiscard]] double MeanDelayMs() const;
};

class ReleaseScheduler {
 public:
  ReleaseScheduler(std::chrono::nanoseconds delay, std::chrono::nanoseconds jitter, double loss,
                   std::uint64_t seed);
  /// The profile's delay, jitter and loss (its rate and cut are the caller's).
  ReleaseScheduler(const LinkProfile& profile, std::uint64_t seed);

  /// A packet that arrived at `arrival`: lost, cut, or queued for release. Every packet
  /// draws the same two numbers whatever its fate, so a seed gives one sequence of fates.
  Fate Admit(std::uint32_t id, TimePoint arrival);
  /// When the first packet in flight is due; nullopt when none is in flight.
  [[nodiscard]] std::optional<TimePoint> NextRelease() const;
  /// The packets due at `now`, in order of arrival (counted as passed), appended to *due.
  void TakeDue(TimePoint now, std::vector<InFlight>* due);
  /// Cuts or restores the link. Cutting drops what is in flight: their ids are appended to
  /// *dropped (counted as cut). Returns whether the state changed.
  bool SetCut(bool cut, std::vector<std::uint32_t>* dropped);
  /// Everything still in flight, handed back uncounted (the program stopping).
  std::vector<InFlight> TakeAll();

  [[nodiscard]] bool cut() const { return cut_; }
  [[nodiscard]] std::size_t in_flight() const { return queue_.size(); }
  [[nodiscard]] const LinkCounters& counters() const { return counters_; }

 private:
  double Uniform01();

  std::chrono::nanoseconds delay_;
  std::chrono::nanoseconds jitter_;
  double loss_;
  std::mt19937_64 rng_;
  bool cut_ = false;
  std::optional<TimePoint> last_release_;
  std::deque<InFlight> queue_;  // release times never decrease: a FIFO is the release order
  LinkCounters counters_;
};

}  // namespace rover::link
