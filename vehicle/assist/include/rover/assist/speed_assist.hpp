#pragma once
// Speed assistance (docs/ASSIST.md "Speed assistance"; off unless the vehicle's
// `assist.speed_assist` is set): from each prediction, the forward speed at which the
// rover can still stop, at its deceleration limit, a margin short of where the
// prediction says it must not go (a riser a pod cannot climb or cannot reach, ground
// where the tip-over stability is critical), and slower where the stability is low.
// The vehicle's controller caps forward speed at it unless the operator's command
// overrides it. Pure, no allocation.
#include <array>
#include <cstddef>

#include "rover/assist/predictor.hpp"

namespace rover::assist {

struct SpeedAssistOptions {
  double decel_mps2 = 1.5;  ///< the vehicle's forward deceleration limit
  /// A limit stands until the next prediction [s]: the rover may go on at it this long
  /// before it brakes (the vehicle's prediction period; 0: a limit of every instant).
  double update_period_s = 0.2;
  double stop_margin_m = 0.10;       ///< stop this far short of the place
  double stability_warn = 0.5;       ///< below: slow down ...
  double stability_critical = 0.25;  ///< ... to min_speed_mps at this; below it: stop before
  double hysteresis = 0.05;          ///< a slow-down ends once the stability ahead is this much above warn
  /// A riser judged one a pod cannot climb stays so until its margin is this much above 1.
  double climb_hysteresis = 0.10;
  double cruise_mps = 1.0;      ///< the speed that needs no assistance (the vehicle's limit)
  double min_speed_mps = 0.05;  ///< the slowest it slows to in the warning band
};

struct SpeedLimit {
  double vx_max_mps = 0.0;  ///< infinity: no limit
  const char* reason = "";  ///< static text (the vehicle's mode detail)
};

class SpeedAssist {
 public:
  explicit SpeedAssist(SpeedAssistOptions options = {}) : options_(options) {}
  /// The limit for this prediction (none for an invalid one: the vehicle's other
  /// fail-safes cover a vehicle without an estimate).
  const SpeedLimit& Update(const Prediction& p);
  [[nodiscard]] const SpeedLimit& limit() const { return out_; }

 private:
  [[nodiscard]] double StopSpeed(double distance_m) const;
  /// The stop before every riser a pod cannot climb; remembers them (held_).
  void StopBeforeRisers(const Prediction& p);
  [[nodiscard]] bool Held(int pod, double x_m) const;
  void Cap(double vx_max_mps, const char* reason);

  struct HeldRiser {
    int pod = 0;
    double x_m = 0.0;
  };

  SpeedAssistOptions options_;
  SpeedLimit out_;
  bool slowing_ = false;
  std::array<HeldRiser, kMaxRisers> held_{};
  std::size_t n_held_ = 0;
};

}  // namespace rover::assist
