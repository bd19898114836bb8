// The warning line of a prediction (docs/ASSIST.md "Warnings").
#include "rover/assist/warnings.hpp"

#include <cmath>
#include <cstdio>

namespace rover::assist {
namespace {

const char* PodName(int pod) { return pod == model::kCentralPod ? "central" : "rear"; }

}  // namespace

bool WarningTracker::Seen(const Event& e) const {
  for (const Event& s : seen_) {
    if (s.kind == e.kind && s.level == e.level && std::abs(s.x_m - e.x_m) < kSameRiserM) return true;
  }
  return false;
}

void WarningTracker::Remember(const Event& e) {
  seen_[next_] = e;
  next_ = (next_ + 1) % seen_.size();
}

const Warning& WarningTracker::Update(const Prediction& p) {
  out_ = Warning{};
  if (!p.valid) return out_;
  // The most urgent riser: the highest level, then the soonest.
  const RiserAhead* riser = nullptr;
  WarningLevel riser_level = WarningLevel::kNone;
  for (std::size_t i = 0; i < p.n_risers; ++i) {
    const RiserAhead& r = p.risers[i];
    const WarningLevel level =
        !r.known_at_contact || r.climb.climbable ? WarningLevel::kWarn : WarningLevel::kCritical;
    if (riser == nullptr || level > riser_level ||
        (level == riser_level && r.distance_m < riser->distance_m)) {
      riser = &r;
      riser_level = level;
    }
  }
  const WarningLevel stab_level = p.min_stability < options_.stability_critical ? WarningLevel::kCritical
                                  : p.min_stability < options_.stability_warn   ? WarningLevel::kWarn
                                                                                : WarningLevel::kNone;
  if (stab_level != WarningLevel::kNone && stab_level >= riser_level) {
    const double ahead = p.min_stability_distance_m;
    std::snprintf(out_.text.data(), out_.text.size(), "tip-over margin %.2f %.1f m ahead%s", p.min_stability,
                  ahead, stab_level == WarningLevel::kCritical ? ": near tipping" : "");
    out_.level = stab_level;
    out_.new_event = !stability_active_;
    stability_active_ = true;
    return out_;
  }
  stability_active_ = stab_level != WarningLevel::kNone;
  if (riser == nullptr) return out_;
  const char* what = riser->height_m > 0.0 ? "riser" : "drop";
  const char* at_least = riser->complete ? "" : ">= ";
  char when[32];
  if (std::isfinite(riser->time_s)) {
    std::snprintf(when, sizeof when, "in %.1f s", riser->time_s);
  } else {
    std::snprintf(when, sizeof when, "%.2f m ahead", riser->distance_m);
  }
  if (riser->height_m > 0.0 && !riser->known_at_contact) {
    std::snprintf(out_.text.data(), out_.text.size(), "%s pod meets a %s%.2f m %s %s", PodName(riser->pod),
                  at_least, riser->height_m, what, when);
  } else if (riser->height_m > 0.0) {
    std::snprintf(out_.text.data(), out_.text.size(), "%s pod meets a %s%.2f m %s %s: climb margin %.2f%s",
                  PodName(riser->pod), at_least, riser->height_m, what, when, riser->climb.margin,
                  riser->climb.climbable ? "" : " (cannot climb)");
  } else {
    std::snprintf(out_.text.data(), out_.text.size(), "%s pod meets a %s%.2f m %s %s", PodName(riser->pod),
                  at_least, -riser->height_m, what, when);
  }
  out_.level = riser_level;
  const Event e{riser->pod, riser->x_m, riser_level};
  out_.new_event = !Seen(e);
  if (out_.new_event) Remember(e);
  return out_;
}

}  // namespace rover::assist
