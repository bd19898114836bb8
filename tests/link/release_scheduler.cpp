#include "release_scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace rover::link {
namespace {

std::chrono::nanoseconds FromMs(double ms) { return std::chrono::nanoseconds(std::llround(ms * 1e6)); }

}  // namespace

double LinkCounters::MeanDelayMs() const {
  if (passed == 0) return 0.0;
  return static_cast<double>(delay.count()) / 1e6 / static_cast<double>(passed);
}

ReleaseScheduler::ReleaseScheduler(std::chrono::nanoseconds delay, std::chrono::nanoseconds jitter,
                                   double loss, std::uint64_t seed)
    : delay_(delay), jitter_(jitter), loss_(loss), rng_(seed) {}

ReleaseScheduler::ReleaseScheduler(const LinkProfile& profile, std::uint64_t seed)
    : ReleaseScheduler(FromMs(profile.delay_ms), FromMs(profile.jitter_ms), profile.loss, seed) {}

double ReleaseScheduler::Uniform01() {
  // The top 53 bits as a double in [0, 1): std::uniform_real_distribution's draws differ
  // between standard libraries, mt19937_64's output does not.
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

Fate ReleaseScheduler::Admit(std::uint32_t id, TimePoint arrival) {
  const double loss_draw = Uniform01();
  const double jitter_draw = Uniform01();
  if (cut_) {
    ++counters_.cut;
    return Fate::kCut;
  }
  if (loss_draw < loss_) {
    ++counters_.lost;
    return Fate::kLost;
  }
  const auto jitter = std::chrono::nanoseconds(
      std::llround((2.0 * jitter_draw - 1.0) * static_cast<double>(jitter_.count())));
  TimePoint release = arrival + delay_ + jitter;
  if (last_release_) release = std::max(release, *last_release_);
  last_release_ = release;
  queue_.push_back({id, arrival, release});
  return Fate::kQueued;
}

std::optional<TimePoint> ReleaseScheduler::NextRelease() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.front().release;
}

void ReleaseScheduler::TakeDue(TimePoint now, std::vector<InFlight>* due) {
  while (!queue_.empty() && queue_.front().release <= now) {
    const InFlight& p = queue_.front();
    ++counters_.passed;
    counters_.delay += std::chrono::duration_cast<std::chrono::nanoseconds>(p.release - p.arrival);
    due->push_back(p);
    queue_.pop_front();
  }
}

bool ReleaseScheduler::SetCut(bool cut, std::vector<std::uint32_t>* dropped) {
  if (cut == cut_) return false;
  cut_ = cut;
  if (cut) {
    for (const InFlight& p : queue_) dropped->push_back(p.id);
    counters_.cut += queue_.size();
    queue_.clear();
  }
  return true;
}

std::vector<InFlight> ReleaseScheduler::TakeAll() {
  std::vector<InFlight> all(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
  queue_.clear();
  return all;
}

}  // namespace rover::link
