// Speed assistance (docs/ASSIST.md "Speed assistance").
#include "rover/assist/speed_assist.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rover::assist {

double SpeedAssist::StopSpeed(double distance_m) const {
  // v T + v^2 / 2a = d - margin: driving at the limit until the next one, then braking.
  const double a = options_.decel_mps2;
  const double aT = a * options_.update_period_s;
  const double d = std::max(0.0, distance_m - options_.stop_margin_m);
  return std::sqrt(aT * aT + 2.0 * a * d) - aT;
}

void SpeedAssist::Cap(double vx_max_mps, const char* reason) {
  if (vx_max_mps < out_.vx_max_mps) out_ = SpeedLimit{vx_max_mps, reason};
}

bool SpeedAssist::Held(int pod, double x_m) const {
  for (std::size_t k = 0; k < n_held_; ++k) {
    if (held_[k].pod == pod && std::abs(held_[k].x_m - x_m) < kSameRiserM) return true;
  }
  return false;
}

void SpeedAssist::StopBeforeRisers(const Prediction& p) {
  // Only what the traced ground says: a riser whose contact configuration stands on
  // it, and a pod eq. 11 says cannot climb there. The verdict holds until the margin
  // clears 1 by climb_hysteresis: the margin rides on the estimate's body pitch, which
  // moves while the rover brakes and stands before the riser, and a flicker must not
  // drive it on. The rover stops before the first pod still to meet the riser: a
  // central pod that climbed one the rear pod cannot would leave it straddling it.
  std::array<HeldRiser, kMaxRisers> held{};
  std::size_t n_held = 0;
  for (std::size_t i = 0; i < p.n_risers; ++i) {
    const RiserAhead& r = p.risers[i];
    if (!r.known_at_contact) continue;
    const bool still_held =
        r.climb.eq11_valid && r.climb.margin < 1.0 + options_.climb_hysteresis && Held(r.pod, r.x_m);
    if (r.climb.climbable && !still_held) continue;
    double distance_m = r.distance_m;
    for (std::size_t k = 0; k < p.n_risers; ++k) {
      if (std::abs(p.risers[k].x_m - r.x_m) < kSameRiserM) {
        distance_m = std::min(distance_m, p.risers[k].distance_m);
      }
    }
    Cap(StopSpeed(distance_m), "speed assistance: stopping before a riser a pod cannot climb");
    held[n_held++] = HeldRiser{r.pod, r.x_m};
  }
  held_ = held;
  n_held_ = n_held;
}

const SpeedLimit& SpeedAssist::Update(const Prediction& p) {
  out_ = SpeedLimit{std::numeric_limits<double>::infinity(), ""};
  if (!p.valid) return out_;
  StopBeforeRisers(p);
  // Where the body's ground is known: the first critical place, and the least stability.
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.n_samples; ++k) {
    const PredictedSample& s = p.samples[k];
    if (!s.known[0]) break;
    if (!s.placed) continue;  // the front pod's ground ahead is extrapolated: no verdict
    least = std::min(least, s.stability);
    if (s.stability < options_.stability_critical) {
      Cap(StopSpeed(std::abs(s.distance_m)), "speed assistance: stopping before critical tip-over stability");
      break;
    }
  }
  const double release = options_.stability_warn + (slowing_ ? options_.hysteresis : 0.0);
  slowing_ = least < release;
  if (slowing_) {
    const double f = std::clamp(
        (least - options_.stability_critical) / (options_.stability_warn - options_.stability_critical), 0.0,
        1.0);
    Cap(options_.min_speed_mps + f * (options_.cruise_mps - options_.min_speed_mps),
        "speed assistance: slowing for low tip-over stability ahead");
  }
  return out_;
}

}  // namespace rover::assist
