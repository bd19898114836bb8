// Speed assistance (docs/ASSIST.md "Speed assistance").
#include "rover/assist/speed_assist.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rover::assist {
namespace {

// Two pods' risers this close along the path are the same riser [m].
constexpr double kSameRiserM = 0.05;

}  // namespace

double SpeedAssist::StopSpeed(double distance_m) const {
  return std::sqrt(2.0 * options_.decel_mps2 * std::max(0.0, distance_m - options_.stop_margin_m));
}

const SpeedLimit& SpeedAssist::Update(const Prediction& p) {
  out_ = SpeedLimit{std::numeric_limits<double>::infinity(), ""};
  if (!p.valid) return out_;
  const auto cap = [&](double v, const char* reason) {
    if (v < out_.vx_max_mps) out_ = SpeedLimit{v, reason};
  };
  // Only what the traced ground says: a riser whose contact configuration stands on
  // it, and a pod eq. 11 says cannot climb there. The rover stops before the first pod
  // still to meet it: a central pod that climbed a riser the rear pod cannot would leave
  // the rover straddling it.
  for (std::size_t i = 0; i < p.n_risers; ++i) {
    const RiserAhead& r = p.risers[i];
    if (!r.known_at_contact || r.climb.climbable) continue;
    double distance_m = r.distance_m;
    for (std::size_t k = 0; k < p.n_risers; ++k) {
      if (std::abs(p.risers[k].x_m - r.x_m) < kSameRiserM)
        distance_m = std::min(distance_m, p.risers[k].distance_m);
    }
    cap(StopSpeed(distance_m), "speed assistance: stopping before a riser a pod cannot climb");
  }
  // Where the body's ground is known: the first critical place, and the least stability.
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.n_samples; ++k) {
    const PredictedSample& s = p.samples[k];
    if (!s.known[0]) break;
    if (!s.placed) continue;  // the front pod's ground ahead is extrapolated: no verdict
    least = std::min(least, s.stability);
    if (s.stability < options_.stability_critical) {
      cap(StopSpeed(std::abs(s.distance_m)), "speed assistance: stopping before critical tip-over stability");
      break;
    }
  }
  const double release = options_.stability_warn + (slowing_ ? options_.hysteresis : 0.0);
  slowing_ = least < release;
  if (slowing_) {
    const double f = std::clamp(
        (least - options_.stability_critical) / (options_.stability_warn - options_.stability_critical), 0.0,
        1.0);
    cap(options_.min_speed_mps + f * (options_.cruise_mps - options_.min_speed_mps),
        "speed assistance: slowing for low tip-over stability ahead");
  }
  return out_;
}

}  // namespace rover::assist
