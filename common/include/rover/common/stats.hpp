#pragma once
// Small fixed-capacity statistics used for loop timing and latency reports.
#include <cstddef>
#include <vector>

namespace rover {

/// Keeps the last `capacity` samples (a ring) and reports percentiles over them.
/// Add() never allocates after construction, so it is safe in the control loop.
class RollingStats {
 public:
  explicit RollingStats(std::size_t capacity);
  void Add(double value);
  void Clear();
  [[nodiscard]] std::size_t Count() const { return count_; }
  /// Percentile in [0, 100] by nearest rank over the retained samples; 0 when empty.
  /// Allocates a scratch copy: call it from reporting code, not from the hot path.
  [[nodiscard]] double Percentile(double p) const;
  [[nodiscard]] double Max() const;
  [[nodiscard]] double Mean() const;

 private:
  std::vector<double> samples_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

/// Percentile by nearest rank of an arbitrary sample set (sorted copy); 0 when empty.
[[nodiscard]] double Percentile(std::vector<double> values, double p);

}  // namespace rover
