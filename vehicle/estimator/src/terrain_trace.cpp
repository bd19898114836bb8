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
      offset_tolerance_m_(options.trace_offset_tolerance_m),
      turned_slope_tan_(std::tan(options.trace_turned_slope_rad)),
      reset_after_rest_s_(options.trace_reset_after_rest_s) {}

void Estimator::TerrainTrace::Reset() {
  for (auto& ring : bins_) ring.fill(TraceBin{});
  track_x_m_ = 0.0;
  heading_rad_ = 0.0;
  x_O_m_ = y_O_m_ = 0.0;
  rest_time_s_ = 0.0;
}

void Estimator::TerrainTrace::Advance(double dt, double v_forward_mps, double yaw_rate_radps) {
  track_x_m_ += dt * v_forward_mps;
  // O moves along the heading (no sideways velocity at the central axle: a skid-steered
  // turn is about a point level with it).
  const double heading_mid = heading_rad_ + 0.5 * dt * yaw_rate_radps;
  x_O_m_ += dt * v_forward_mps * std::cos(heading_mid);
  y_O_m_ += dt * v_forward_mps * std::sin(heading_mid);
  heading_rad_ = Wrap(heading_rad_ + dt * yaw_rate_radps);
}

void Estimator::TerrainTrace::CountRest(double dt) {
  rest_time_s_ += dt;
  if (rest_time_s_ > reset_after_rest_s_) Reset();
}

void Estimator::TerrainTrace::Record(std::size_t pod, double x_from_O_m, double eps, double cross_slope) {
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
  // The heading, place and cross slope of the bin's latest sample: a bin re-traced
  // after a turn is judged by where it was traced last.
  b.cos_heading = std::cos(heading_rad_);
  b.sin_heading = std::sin(heading_rad_);
  b.x_m = x_O_m_ + x_from_O_m * b.cos_heading;
  b.y_m = y_O_m_ + x_from_O_m * b.sin_heading;
  b.slope = std::tan(eps);
  b.cross_slope = cross_slope;
  ++b.n;
}

// A bin is the ground the axle at (x_m, y_m) in the odometric plane meets now, heading
// (c, s) = (cos, sin), if the axle passes where the bin was traced (across the heading),
// and if the slope along the heading on the traced plane is the traced one: a turn on a
// cross slope (or a steep one) turns the direction a pod meets on the same ground. The
// slopes a (now) and b (traced) are compared as directions, atan(a) - atan(b) =
// atan((a - b) / (1 + a b)), without a trigonometric call per bin.
bool Estimator::TerrainTrace::SameGround(const TraceBin& b, double x_m, double y_m, double c,
                                         double s) const {
  const double lateral_m = -s * (b.x_m - x_m) + c * (b.y_m - y_m);
  if (std::abs(lateral_m) > offset_tolerance_m_) return false;
  const double cos_turned = c * b.cos_heading + s * b.sin_heading;
  const double sin_turned = s * b.cos_heading - c * b.sin_heading;
  const double slope_now = b.slope * cos_turned + b.cross_slope * sin_turned;
  const double denom = 1.0 + slope_now * b.slope;
  return denom > 0.0 && std::abs(slope_now - b.slope) <= turned_slope_tan_ * denom;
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
  const double c = std::cos(heading_rad_);
  const double s = std::sin(heading_rad_);
  const double axle_x_m = x_O_m_ + x_from_O_m * c;
  const double axle_y_m = y_O_m_ + x_from_O_m * s;
  for (long i = lo; i <= hi; ++i) {
    const TraceBin& b = bins_[pod][static_cast<std::size_t>(((i % kTraceBins) + kTraceBins) % kTraceBins)];
    // Every bin of the window traced (a gap is ground nobody saw), and the same ground.
    if (b.index != i || b.n == 0) return false;
    if (!SameGround(b, axle_x_m, axle_y_m, c, s)) return false;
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
