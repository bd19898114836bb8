// The terrain trace (docs/ESTIMATOR.md "The terrain trace"): the path directions the
// pods ahead rolled over, recorded against an along-track coordinate, for the pods that
// follow. The inertial filter records it and anchors on it (src/inertial_filter.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include "estimator_internal.hpp"

namespace rover::estimator {

Estimator::TerrainTrace::TerrainTrace(const EstimatorOptions& options)
    : window_m_(options.trace_window_m),
      uniform_rad_(options.trace_uniform_rad),
      heading_tolerance_rad_(options.trace_heading_tolerance_rad),
      reset_after_rest_s_(options.trace_reset_after_rest_s) {}

void Estimator::TerrainTrace::Reset() {
  for (auto& ring : bins_) ring.fill(TraceBin{});
  track_x_m_ = 0.0;
  heading_rad_ = 0.0;
  rest_time_s_ = 0.0;
}

void Estimator::TerrainTrace::Advance(double dt, double v_forward_mps, double yaw_rate_radps) {
  track_x_m_ += dt * v_forward_mps;
  heading_rad_ = Wrap(heading_rad_ + dt * yaw_rate_radps);
}

void Estimator::TerrainTrace::CountRest(double dt) {
  rest_time_s_ += dt;
  if (rest_time_s_ > reset_after_rest_s_) Reset();
}

void Estimator::TerrainTrace::Record(std::size_t pod, double x_from_O_m, double eps) {
  const double x_m = track_x_m_ + x_from_O_m;
  const auto index = static_cast<long>(std::floor(x_m / kTraceBinM));
  TraceBin& b = bins_[pod][static_cast<std::size_t>(((index % kTraceBins) + kTraceBins) % kTraceBins)];
  if (b.index != index) {
    b = TraceBin{};
    b.index = index;
    b.eps_min = b.eps_max = eps;
  }
  b.eps_min = std::min(b.eps_min, eps);
  b.eps_max = std::max(b.eps_max, eps);
  b.eps_sum += eps;
  // The heading of the bin's latest sample: a bin re-traced after a turn is judged by
  // the heading it was traced at last.
  b.heading_rad = heading_rad_;
  ++b.n;
}

bool Estimator::TerrainTrace::Direction(std::size_t pod, double x_from_O_m, double* eps) const {
  const double x_m = track_x_m_ + x_from_O_m;
  const double w = window_m_;
  const auto lo = static_cast<long>(std::floor((x_m - w) / kTraceBinM));
  const auto hi = static_cast<long>(std::floor((x_m + w) / kTraceBinM));
  if (hi - lo + 1 > kTraceBins) return false;
  double e_min = std::numeric_limits<double>::infinity();
  double e_max = -e_min;
  double sum = 0.0;
  int n = 0;
  for (long i = lo; i <= hi; ++i) {
    const TraceBin& b = bins_[pod][static_cast<std::size_t>(((i % kTraceBins) + kTraceBins) % kTraceBins)];
    // Every bin of the window traced (a gap is ground nobody saw) at the current heading.
    if (b.index != i || b.n == 0) return false;
    if (std::abs(Wrap(b.heading_rad - heading_rad_)) > heading_tolerance_rad_) return false;
    e_min = std::min(e_min, b.eps_min);
    e_max = std::max(e_max, b.eps_max);
    if (e_max - e_min > uniform_rad_) return false;
    sum += b.eps_sum;
    n += b.n;
  }
  *eps = sum / n;
  return true;
}

}  // namespace rover::estimator
