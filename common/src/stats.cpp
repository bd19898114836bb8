#include "rover/common/stats.hpp"

#include <algorithm>
#include <cmath>

#include "rover/common/status.hpp"

namespace rover {

RollingStats::RollingStats(std::size_t capacity) : samples_(capacity, 0.0) {
  ROVER_CHECK(capacity > 0, "RollingStats: capacity must be > 0");
}

void RollingStats::Add(double value) {
  samples_[next_] = value;
  next_ = (next_ + 1) % samples_.size();
  if (count_ < samples_.size()) ++count_;
}

void RollingStats::Clear() {
  next_ = 0;
  count_ = 0;
}

double RollingStats::Percentile(double p) const {
  return rover::Percentile(
      std::vector<double>(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(count_)), p);
}

double RollingStats::Max() const {
  if (count_ == 0) return 0.0;
  return *std::max_element(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(count_));
}

double RollingStats::Mean() const {
  if (count_ == 0) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < count_; ++i) sum += samples_[i];
  return sum / static_cast<double>(count_);
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double clamped = std::clamp(p, 0.0, 100.0);
  // Nearest rank: the smallest value with at least p% of the samples at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(clamped / 100.0 * static_cast<double>(values.size())));
  return values[rank == 0 ? 0 : rank - 1];
}

}  // namespace rover
