// Operator assistance in the vehicle (docs/ASSIST.md).
#include "rover/vehicle/assistance.hpp"

#include <cmath>

namespace rover::vehicle {

assist::EstimateSample EstimateSampleOf(const CycleOutput& out, double dt_s) {
  const ConfigurationEstimate& e = out.estimate;
  assist::EstimateSample s;
  s.dt_s = dt_s;
  s.valid = e.valid && e.velocity_valid;
  s.v_forward_mps = e.v_O_H_mps[0];
  s.v_up_mps = e.v_O_H_mps[1];
  s.yaw_rate_radps = out.body_gyro_valid ? out.body_gyro_radps.z() : 0.0;
  s.body_pitch_rad = e.body_pitch_rad;
  s.body_roll_rad = e.body_roll_rad;
  s.config = e.config;
  s.in_contact = {true, e.front.in_contact, e.rear.in_contact};
  return s;
}

namespace {

// The vehicle's own forward limits and the assistance's thresholds.
assist::SpeedAssistOptions SpeedAssistOptionsOf(const VehicleConfig& config) {
  const control::AxisLimit& vx = config.control.limits.axes[model::kVx];
  assist::SpeedAssistOptions o;
  o.decel_mps2 = vx.max_decel;
  o.update_period_s = config.assist.prediction_rate_hz > 0.0 ? 1.0 / config.assist.prediction_rate_hz : 0.0;
  o.cruise_mps = vx.max_abs;
  o.stop_margin_m = config.assist.stop_margin_m;
  o.stability_warn = config.assist.stability_warn;
  o.stability_critical = config.assist.stability_critical;
  return o;
}

}  // namespace

Assistance::Assistance(const VehicleConfig& config)
    : config_(config),
      memory_(config.geometry),
      predictor_(config.geometry),
      warnings_(assist::WarningOptions{config.assist.stability_warn, config.assist.stability_critical}),
      speed_(SpeedAssistOptionsOf(config)) {}

bool Assistance::Observe(const CycleOutput& out) {
  const double t = out.sensor_stamp_s;
  if (!std::isfinite(t) || (last_stamp_s_ >= 0.0 && t < last_stamp_s_)) return false;
  const double dt = last_stamp_s_ < 0.0 ? 0.0 : t - last_stamp_s_;
  last_stamp_s_ = t;
  memory_.Update(EstimateSampleOf(out, dt));
  if (config_.assist.prediction_rate_hz <= 0.0 || t < next_prediction_s_) return false;
  // On a fixed schedule, so that states arriving 20 ms apart still make the rate; after a
  // gap (no states) the schedule starts again from now.
  const double period_s = 1.0 / config_.assist.prediction_rate_hz;
  next_prediction_s_ += period_s;
  if (next_prediction_s_ < t) next_prediction_s_ = t + period_s;
  return true;
}

const assist::Prediction& Assistance::Predict(const CycleOutput& out, const assist::Pose2& pose) {
  const assist::Prediction& p = predictor_.Predict(memory_, out.control.limited[model::kVx],
                                                   out.control.limited[model::kWz], pose, 0.0);
  warnings_.Update(p);
  if (config_.assist.speed_assist) speed_limit_ = speed_.Update(p);
  return p;
}

}  // namespace rover::vehicle
