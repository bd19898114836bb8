#include "rover/vehicle/cycle.hpp"

#include <algorithm>

namespace rover::vehicle {

VehicleCycle::VehicleCycle(const VehicleConfig& config, const Clock& clock,
                           std::unique_ptr<ConfigurationSource> estimator)
    : config_(config),
      clock_(clock),
      controller_(config.control, clock),
      estimator_(std::move(estimator)),
      wheel_shaper_(config.wheel_shaper) {
  out_.estimate = estimator_->Estimate();
  // The step-climb check depends on geometry and loads only: once.
  out_.climb = model::StepClimb(config_.geometry, config_.climb_step_height_m,
                                model::DefaultClimbLoads(config_.geometry));
}

const CycleOutput& VehicleCycle::Compute(double dt_s, const hw::Health& plant) {
  out_.plant = plant;
  // After an event-driven application the limits step over the time since it, so
  // that the two paths together never exceed an acceleration limit.
  const int64_t now_ns = clock_.MonotonicNs();
  const double step_s =
      applied_since_compute_ ? std::clamp(NsToS(now_ns - last_apply_mono_ns_), 0.0, dt_s) : dt_s;
  last_apply_mono_ns_ = now_ns;
  applied_since_compute_ = false;
  out_.estimate = estimator_->Estimate();
  shared_estimate_ = out_.estimate;
  shared_plant_ = plant;
  // Degraded mode on an uncertain estimate, with hysteresis on the largest gamma sigma.
  const auto& sig = out_.estimate.gamma_sigma_rad;
  const double worst = std::max({sig[0], sig[1], sig[2]});
  // Only a valid estimate is judged: without one the vehicle stands anyway ("waiting
  // for sensor data"), and the estimator's start-up sigma would say DEGRADED there.
  const bool check_uncertain = config_.estimate_uncertain_enter_rad > 0.0 && out_.estimate.valid;
  if (check_uncertain && !uncertain_ && worst > config_.estimate_uncertain_enter_rad) uncertain_ = true;
  if (uncertain_ && (!out_.estimate.valid || worst < config_.estimate_uncertain_exit_rad)) uncertain_ = false;
  out_.estimate_uncertain = uncertain_;
  out_.control = controller_.Step(step_s, last_singular_, uncertain_);
  GateAndShape(out_.estimate, plant, step_s, &out_.control, &out_.inverse, &out_.wheel_command_radps,
               &out_.wheels_enabled);
  return out_;
}

void VehicleCycle::GateAndShape(const ConfigurationEstimate& estimate, const hw::Health& plant, double step_s,
                                control::ControlOutput* control, model::InverseResult* inverse,
                                model::WheelRates* wheel_command_radps, bool* wheels_enabled) {
  *inverse = InverseOn(estimate, control->limited);
  // Fail safe: an e-stop zeroes the wheels at once; a plant we cannot trust or an
  // estimator without data never gets motion.
  const bool allow = !control->zero_now && plant.ok && estimate.valid;
  if (!plant.ok) {
    control->mode = control::Mode::kStopped;
    control->detail = plant.reason;
  } else if (!estimate.valid) {
    // Not driving, and saying why (waiting for sensors, calibrating the IMUs) instead of
    // the controller's "driving" or "no command yet"; the reasons of the other modes
    // (e-stop, watchdog, a stop command) come first.
    if (control->mode == control::Mode::kDriving || control->mode == control::Mode::kDegraded) {
      control->mode = control::Mode::kStopped;
      control->detail = estimate.not_ready_reason;
    } else if (control->mode == control::Mode::kStarting) {
      control->detail = estimate.not_ready_reason;
    }
  }
  if (!plant.ok || !estimate.valid) {
    controller_.HoldAtRest();
    control->limited = model::Twist::Zero();
  }
  *wheels_enabled = allow;
  // Every wheel command through the acceleration limit (a stop is immediate); the
  // singular flag the controller sees next has hysteresis. Both paths share the
  // shaper, so its step is the time since the last application of either path.
  *wheel_command_radps = wheel_shaper_.Step(
      inverse->wheel_rates_radps, inverse->singular, inverse->b_min_abs, allow, step_s,
      control->mode == control::Mode::kDriving || control->mode == control::Mode::kDegraded);
  last_singular_ = wheel_shaper_.singular();
}

const CycleOutput& VehicleCycle::Observe(const std::vector<hw::SensorFrame>& frames) {
  for (const auto& frame : frames) {
    estimator_->Update(frame);
    if (frame.wheels.valid) {
      for (std::size_t i = 0; i < model::kNumWheels; ++i) {
        out_.wheel_measured_radps[static_cast<Eigen::Index>(i)] = frame.wheels.rate_radps[i];
      }
      out_.wheel_angle_rad = frame.wheels.angle_rad;
      out_.wheel_stamp_s = frame.stamp_s;
    }
  }
  if (!frames.empty()) {
    last_frame_ = frames.back();
    has_frame_ = true;
    out_.sensor_seq = last_frame_.seq;
    out_.sensor_stamp_s = last_frame_.stamp_s;
  }
  out_.estimate = estimator_->Estimate();
  out_.body_gyro_valid = out_.estimate.body_rate_valid;
  if (out_.body_gyro_valid) out_.body_gyro_radps = out_.estimate.w_B_radps;
  return out_;
}

model::InverseResult VehicleCycle::InverseOnEstimate() const {
  return InverseOn(out_.estimate, out_.control.limited);
}

model::InverseResult VehicleCycle::InverseOn(const ConfigurationEstimate& estimate,
                                             const model::Twist& limited) const {
  // The operator's "forward" is along the central pod's ground (model::AlongCentralGround):
  // a body-frame forward velocity on a slope under a level body asks for slip.
  const model::Twist V_WB_B = model::AlongCentralGround(estimate.config, model::Twist(limited));
  model::ModelOptions options;
  options.b_damping = config_.inverse_b_damping;
  return model::InverseVelocity(config_.geometry, estimate.config, V_WB_B,
                                config_.geometry.wheel_rate_limit_radps, options);
}

const CommandApplication& VehicleCycle::ApplyNow() {
  const int64_t now_ns = clock_.MonotonicNs();
  // Before the first cycle there is nothing to ramp from: no time has passed.
  application_.dt_s = last_apply_mono_ns_ < 0 ? 0.0 : std::max(0.0, NsToS(now_ns - last_apply_mono_ns_));
  last_apply_mono_ns_ = now_ns;
  applied_since_compute_ = true;
  application_.control = controller_.Step(application_.dt_s, last_singular_, uncertain_);
  GateAndShape(shared_estimate_, shared_plant_, application_.dt_s, &application_.control,
               &application_.inverse, &application_.wheel_command_radps, &application_.wheels_enabled);
  return application_;
}

void VehicleCycle::Rehearse() {
  // Only the loop thread writes out_ and the estimator; the controller (shared with
  // the DDS callbacks) is not touched.
  rehearsal_ = InverseOnEstimate();
  if (has_frame_) estimator_->Rehearse(last_frame_);
}

void ComputeMonitoring(const VehicleConfig& config, CycleOutput* out) {
  out->forward = model::ForwardVelocity(config.geometry, out->estimate.config, out->wheel_measured_radps,
                                        model::MeasuredRatesOptions());
  out->traction =
      model::Traction(config.geometry, out->estimate.config, config.geometry.wheel_torque_limit_nm);
}

}  // namespace rover::vehicle
