// The in-process closed loop: see closed_loop_harness.hpp.
#include "closed_loop_harness.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <memory>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/common/units.hpp"
#include "rover/control/wheel_shaper.hpp"
#include "rover/estimator/calibration_procedure.hpp"
#include "rover/model/model.hpp"
#include "rover/sim/simulator.hpp"
#include "rover/vehicle/cycle.hpp"
#include "rover/vehicle/estimator_source.hpp"

namespace rover::estimator::closed_loop {
namespace {

using rover::kPi;
constexpr double kAccelMps2 = 0.8;        // the vehicle controller's acceleration limit
constexpr double kVehicleBDamping = 0.1;  // [command] inverse_b_damping

double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// The vehicle's own estimator source (vehicle::EstimatorSource: the IMU calibration,
// then the estimator) as the cycle's configuration source; with `truth` the model runs
// on the simulator's true configuration instead (the estimator watching).
class HarnessSource final : public vehicle::ConfigurationSource {
 public:
  HarnessSource(std::unique_ptr<vehicle::EstimatorSource> inner, const sim::GroundTruth* truth)
      : inner_(std::move(inner)), truth_(truth) {}
  void Update(const hw::SensorFrame& frame) override {
    inner_->Update(frame);
    estimate_ = inner_->Estimate();
    if (truth_ != nullptr && estimate_.valid) {
      estimate_.config = truth_->config;
      estimate_.gamma_sigma_rad = {0.0, 0.0, 0.0};
    }
  }
  [[nodiscard]] const vehicle::ConfigurationEstimate& Estimate() const override { return estimate_; }
  [[nodiscard]] const vehicle::EstimatorSource& inner() const { return *inner_; }

 private:
  std::unique_ptr<vehicle::EstimatorSource> inner_;
  const sim::GroundTruth* truth_;
  vehicle::ConfigurationEstimate estimate_;
};

void PrintCalibration(const char* course, const Calibration& c) {
  std::printf(
      "%s calibration: %d samples with |gamma error| > %.0f deg, %d below (%d of them moving), %d "
      "missed no-slip\n",
      course, c.large, kLargeErrorDeg, c.small, c.moving, c.missed);
  std::printf("%s   the error within 2 sigma on %.1f %% of the large-error samples\n", course,
              100.0 * c.large_within_2sigma / std::max(1, c.large));
  for (std::size_t i = 0; i < kSigmaThresholdsDeg.size(); ++i) {
    std::printf(
        "%s   sigma > %4.1f deg: %5.1f %% of large-error samples, %5.1f %% of the others (%5.1f %% "
        "moving), %5.1f %% of missed no-slip samples\n",
        course, kSigmaThresholdsDeg[i], 100.0 * c.large_above[i] / std::max(1, c.large),
        100.0 * c.small_above[i] / std::max(1, c.small), 100.0 * c.moving_above[i] / std::max(1, c.moving),
        100.0 * c.missed_above[i] / std::max(1, c.missed));
  }
}

// Every length of the mechanism times `scale` (masses, limits and g unchanged).
model::Geometry ScaledGeometry(model::Geometry g, double scale) {
  g.wheel_radius_m *= scale;
  g.half_track_m *= scale;
  g.p_OC0_B *= scale;
  for (model::EndPodGeometry* pod : {&g.front, &g.rear}) {
    pod->p_OJ_B *= scale;
    pod->p_JC_P *= scale;
  }
  return g;
}

// The simulator: the vehicle's geometry (times run.sim_geometry_scale: a plant that is
// not what the vehicle believes) and IMU mountings, its IMU model unless the run names one.
sim::SimOptions SimOptionsFor(const LoopRun& run, const vehicle::VehicleConfig& vc) {
  sim::SimOptions so;
  const std::string imu = run.sim_imu != nullptr ? run.sim_imu : vc.sim.imu;
  if (imu == "calibrated" || run.legacy_imu) sim::UseCalibratedSensors(&so);
  so.geometry = ScaledGeometry(vc.geometry, run.sim_geometry_scale);
  so.imu_mounting = vc.imu.calibration.mounting;
  for (std::size_t k = 0; k < 3; ++k) {
    if (std::isfinite(run.sim_imu_time_offset_s[k])) so.imu_time_offset_s[k] = run.sim_imu_time_offset_s[k];
  }
  so.course = sim::BuiltinCourse(run.course).value();
  so.seed = run.seed;
  so.imu_unit_seed = run.seed + 1000;  // another unit with every seed
  so.joint_encoders_enabled = false;
  so.sensor_noise = true;
  if (run.legacy_imu) {
    so.imu.motion_acceleration = false;
    so.imu.gyro_noise_density_radps_rthz = 3.0e-4;
    so.imu.accel_noise_density_mps2_rthz = 1.5e-3;
    so.imu.gyro_bias_walk_radps_rts = 0.0;
    so.imu.accel_bias_walk_mps2_rts = 0.0;
  }
  return so;
}

// The vehicle's estimator options (vehicle::EstimatorOptionsFor), joint encoders off,
// with the run's variants.
EstimatorOptions EstimatorOptionsFor(const LoopRun& run, const vehicle::VehicleConfig& vc) {
  EstimatorOptions eo = vehicle::EstimatorOptionsFor(vc);
  eo.use_joint_encoders = false;
  eo.inertial_velocity = run.inertial;
  eo.terrain_trace = run.terrain_trace;
  if (!run.hold_ill_conditioned_direction) eo.gamma_ill_conditioned_enter_share = 0.0;
  if (run.legacy_imu) {
    eo.tilt_motion_model = false;
    eo.gyro_noise_density_radps_rthz = 3.0e-4;
    eo.accel_noise_density_mps2_rthz = 1.5e-3;
  }
  return eo;
}

// The calibration file of the procedure with the turn and the drive, made on the run's
// IMU units (the same imu_unit_seed) on flat ground in another power-up, as
// rover-vehicle --calibrate makes it: aligned frames, the procedure's motion as the
// flat-floor wheel rates.
ImuCalibration ProcedureCalibrationFile(const LoopRun& run, const vehicle::VehicleConfig& vc) {
  LoopRun flat = run;
  flat.course = "flat";
  sim::SimOptions so = SimOptionsFor(flat, vc);
  so.seed = run.seed + 7000;  // another power-up: other turn-on offsets and noise
  sim::Simulator sim(so);
  CalibrationProcedureOptions po;
  po.rest_s = 10.0;  // the procedure's default (--calibrate-s)
  po.turn = true;
  po.drive = run.calibration_drive;
  po.gravity_mps2 = vc.geometry.gravity_mps2;
  CalibrationProcedure procedure(po, vc.imu.calibration);
  ImuAligner aligner;
  CalibrationMotion motion;
  for (int k = 0; k < static_cast<int>(120.0 / kDt) && procedure.step() != CalibrationProcedure::Step::kDone;
       ++k) {
    const model::WheelRates rates =
        model::PlanarFlatWheelRates(vc.geometry, motion.vx_mps, 0.0, 0.0, motion.wz_radps);
    if (sim.Step(rates, kDt) != sim::StepStatus::kOk) break;
    hw::SensorFrame f = sim.LatestSensors();
    aligner.Align(&f);
    motion = procedure.Add(f);
  }
  ROVER_CHECK(procedure.step() == CalibrationProcedure::Step::kDone,
              "closed-loop harness: the calibration procedure did not complete on flat ground");
  return procedure.result();
}

// The vehicle's settings with the run's degraded-mode variants.
vehicle::VehicleConfig VehicleConfigFor(const vehicle::VehicleConfig& settings, const LoopRun& run) {
  vehicle::VehicleConfig vc = settings;
  vc.estimator_use_joint_encoders = false;
  if (!std::isnan(run.uncertain_enter_deg)) vc.estimate_uncertain_enter_rad = run.uncertain_enter_deg * kDeg;
  if (!std::isnan(run.uncertain_exit_deg)) vc.estimate_uncertain_exit_rad = run.uncertain_exit_deg * kDeg;
  if (!std::isnan(run.uncertain_scale)) vc.control.uncertain_limit_scale = run.uncertain_scale;
  if (!std::isnan(run.startup_calibration_s)) vc.imu.startup_calibration_s = run.startup_calibration_s;
  if (!run.joint_zero) vc.imu.startup_joint_zero_max_rad = 0.0;
  if (run.calibration_file) vc.imu.calibration = ProcedureCalibrationFile(run, vc);
  return vc;
}

std::unique_ptr<HarnessSource> MakeHarnessSource(const LoopRun& run, const vehicle::VehicleConfig& vc,
                                                 const sim::Simulator& sim) {
  return std::make_unique<HarnessSource>(
      std::make_unique<vehicle::EstimatorSource>(EstimatorOptionsFor(run, vc), vc.imu),
      run.model_on_truth ? &sim.Truth() : nullptr);
}

using PodAngles = std::array<double, 3>;  ///< [central, front, rear] contact angles [rad]

// One closed-loop run: the simulator, the estimator and the control step, stepped
// together at the sensor rate, and the scores the run accumulates.
class ClosedLoop {
 public:
  ClosedLoop(const vehicle::VehicleConfig& settings, const LoopRun& run)
      : run_(run),
        vc_(VehicleConfigFor(settings, run)),
        sim_(SimOptionsFor(run, vc_)),
        g_(vc_.geometry),
        x0_(sim_.Truth().course_x_m),
        pending_source_(MakeHarnessSource(run, vc_, sim_)),
        source_(pending_source_.get()),
        cycle_(vc_, clock_, std::move(pending_source_)),
        period_s_(run.vehicle_cycle ? 1.0 / vc_.loop_rate_hz : kDt),
        // The simulator steps at the sensor rate (config sim.rate_hz, 200 Hz): two frames
        // per 100 Hz vehicle cycle, as SimPlant splits the vehicle's period.
        substeps_(run.vehicle_cycle
                      ? std::max(1, static_cast<int>(std::lround(vc_.sim.rate_hz / vc_.loop_rate_hz)))
                      : 1) {
    if (run.shaped) model_options_.b_damping = kVehicleBDamping;
    r_.control_period_s = period_s_;
    p_WC_prev_ = sim_.Truth().p_WC;
  }

  LoopResult Run() {
    Observe();
    for (int k = 0; k < 100000; ++k) {
      const sim::GroundTruth& t0 = sim_.Truth();
      if (t0.time_s >= run_.duration_s - 1e-9 || t0.course_x_m >= run_.x_end_m) break;
      const PodAngles last_gamma{t0.config.gamma0_rad, t0.config.front.gamma_rad, t0.config.rear.gamma_rad};
      if (run_.vehicle_cycle) {
        if (k % substeps_ == 0) VehicleCommand(t0);
      } else {
        HarnessCommand(t0);
      }
      if (degraded_uncertain_) ++r_.degraded_uncertain_samples;
      if (sim_.Step(rates_, period_s_ / substeps_) != sim::StepStatus::kOk) ++r_.failed_steps;
      const bool sample_missed = ScoreNoSlip();
      r_.commanded_m += v_cmd_ * (period_s_ / substeps_);
      const sim::GroundTruth& t = sim_.Truth();
      r_.travelled_m += t.v_WO_B.x() * (period_s_ / substeps_);
      Observe();
      const EstimatorOutput& out = Est().Output();
      ++r_.estimator_samples;
      r_.inertial_restarts = out.inertial_restarts;
      r_.joint_zero = source_->inner().Estimate().joint_zero;
      for (std::size_t j = 0; j < 3; ++j) r_.trace_anchored_samples[j] += out.trace_anchored[j] ? 1 : 0;
      const PodAngles g_true{t.config.gamma0_rad, t.config.front.gamma_rad, t.config.rear.gamma_rad};
      const PodAngles g_est{out.gamma0_rad, out.front.gamma_rad, out.rear.gamma_rad};
      ScoreRecoveries(t, g_true, g_est, last_gamma);
      if (t.time_s >= run_.trace_t0_s && t.time_s <= run_.trace_t1_s) PrintTrace(t, out, g_true, g_est);
      const FrameDirections frame = FrameDirectionsOf(t, g_true);
      p_WC_prev_ = t.p_WC;
      trace_a2_prev_ = t.config.rear.alpha_rad;
      ScoreAngles(t, out, g_true, g_est, frame, sample_missed);
      if (run_.on_cycle && run_.vehicle_cycle && (k + 1) % substeps_ == 0) run_.on_cycle(t, cycle_);
    }
    return Finish();
  }

 private:
  // The newest sensor frame to the vehicle's cycle (which updates the estimator) or,
  // without the cycle, to the estimator directly.
  void Observe() {
    if (run_.vehicle_cycle) {
      frames_[0] = sim_.LatestSensors();
      cycle_.Observe(frames_);
    } else {
      source_->Update(sim_.LatestSensors());
    }
  }

  // One vehicle cycle: a fresh operator command, the controller, the inverse model on
  // the estimate, the gates and the wheel shaping.
  void VehicleCommand(const sim::GroundTruth& t0) {
    control::BodyTwistCommand c;
    c.vehicle_id = vc_.vehicle_id;
    c.operator_id = "closed-loop-harness";
    c.seq = ++seq_;
    c.stamp_ns = clock_.WallNs();
    const bool resting = t0.time_s < run_.rest_s;
    c.twist[model::kVx] = resting ? 0.0 : run_.vx_mps;
    c.twist[model::kWz] = resting ? 0.0 : run_.wz_radps;
    c.enable = true;
    cycle_.controller().OnCommand(c);
    clock_.AdvanceS(period_s_);
    const vehicle::CycleOutput& co = cycle_.Compute(period_s_, hw::Health::Ok());
    if (co.inverse.invalid_input) ++r_.invalid_inputs;
    if (co.inverse.singular) ++r_.singular_steps;
    rates_ = co.wheels_enabled ? co.wheel_command_radps : model::WheelRates::Zero();
    v_cmd_ = co.control.limited[model::kVx];
    degraded_uncertain_ = co.control.mode == control::Mode::kDegraded && co.estimate_uncertain;
    if (co.estimate_uncertain != last_uncertain_) ++r_.uncertain_transitions;
    last_uncertain_ = co.estimate_uncertain;
  }

  // The control law reimplemented at the sensor rate: an accel-limited ramp of both
  // components, like the vehicle's controller, then the inverse model (and shaping).
  void HarnessCommand(const sim::GroundTruth& t0) {
    const double dv = kAccelMps2 * kDt;
    v_cmd_ = std::clamp(run_.vx_mps, v_cmd_ - dv, v_cmd_ + dv);
    w_cmd_ = std::clamp(run_.wz_radps, w_cmd_ - dv, w_cmd_ + dv);
    const EstimatorOutput& prev = Est().Output();
    rates_ = model::WheelRates::Zero();
    if (!prev.initialized) return;
    const model::Configuration& used = run_.model_on_truth ? t0.config : prev.configuration;
    const model::Twist V_cmd(Eigen::Vector3d(0.0, 0.0, w_cmd_), Eigen::Vector3d(v_cmd_, 0.0, 0.0));
    const model::Twist V = run_.along_ground ? model::AlongCentralGround(used, V_cmd) : V_cmd;
    const model::InverseResult inv =
        model::InverseVelocity(g_, used, V, g_.wheel_rate_limit_radps, model_options_);
    if (inv.invalid_input) ++r_.invalid_inputs;
    if (inv.singular) ++r_.singular_steps;
    rates_ =
        run_.shaped
            ? model::WheelRates(shaper_.Step(inv.wheel_rates_radps, inv.singular, inv.b_min_abs, true, kDt))
            : inv.wheel_rates_radps;
  }

  // The rates that would have rolled without slip for the motion that happened: the
  // command plus each pod's longitudinal slip speed over the wheel radius. True when
  // this step's command missed them.
  bool ScoreNoSlip() {
    const sim::GroundTruth& ts = sim_.Truth();
    const int wheel_pod[6] = {1, 1, 0, 0, 2, 2};
    bool ok = true;
    double max_ns = 0.0;
    double max_cmd = 0.0;
    for (int i = 0; i < 6; ++i) {
      const double ns =
          rates_(i) + ts.slip[static_cast<std::size_t>(wheel_pod[i])].longitudinal_mps / g_.wheel_radius_m;
      if (std::abs(rates_(i) - ns) > std::max(0.05, 0.05 * std::abs(ns))) ok = false;
      max_ns = std::max(max_ns, std::abs(ns));
      max_cmd = std::max(max_cmd, std::abs(rates_(i)));
      r_.max_rate_step_radps = std::max(r_.max_rate_step_radps, std::abs(rates_(i) - last_rates_(i)));
    }
    last_rates_ = rates_;
    ++r_.cycles;
    if (ok) ++r_.cycles_rates_no_slip;
    r_.max_rate_ratio = std::max(r_.max_rate_ratio, max_cmd / std::max(0.1, 2.0 * max_ns));
    return !ok;
  }

  // A new contact: a contact-angle jump of more than 20 deg (a riser), or a pod touching
  // down after it was off the ground (the truth's angle of a pod in the air is the ground
  // below it, not its path's direction, which jumps at the landing). Recovered once the
  // estimate is within 10 deg again.
  void ScoreRecoveries(const sim::GroundTruth& t, const PodAngles& g_true, const PodAngles& g_est,
                       const PodAngles& last_gamma) {
    for (std::size_t j = 0; j < 3; ++j) {
      const bool touchdown = t.in_contact[j] && !was_in_contact_[j];
      was_in_contact_[j] = t.in_contact[j];
      if (std::abs(g_true[j] - last_gamma[j]) > 20.0 * kDeg || touchdown) {
        if (recovering_[j]) ++r_.unrecovered_contacts;  // a new jump before recovery
        jump_time_[j] = t.time_s;
        recovering_[j] = true;
        ++r_.riser_contacts;
      }
      if (recovering_[j] && std::abs(Wrap(g_est[j] - g_true[j])) < 10.0 * kDeg) {
        recovering_[j] = false;
        r_.worst_recovery_s = std::max(r_.worst_recovery_s, t.time_s - jump_time_[j]);
      }
    }
  }

  // The printed time series between run.trace_t0_s and trace_t1_s.
  void PrintTrace(const sim::GroundTruth& t, const EstimatorOutput& out, const PodAngles& g_true,
                  const PodAngles& g_est) const {
    const auto dir_deg = [&](std::size_t j) { return DisplacementElevationRad(t, j) / kDeg; };
    std::printf(
        "   C dir true %6.1f %6.1f %6.1f | rear alpha est %5.1f true %5.1f, rate est %6.3f true %6.3f | "
        "contact %d%d%d | trace-anchored c/r %d%d | body pitch true %6.2f est %6.2f roll true %6.2f est "
        "%6.2f | yaw %6.1f\n",
        dir_deg(0), dir_deg(1), dir_deg(2), out.rear.alpha_rad / kDeg, t.config.rear.alpha_rad / kDeg,
        out.rear.alpha_rate_radps, (t.config.rear.alpha_rad - trace_a2_prev_) / kDt, t.in_contact[0],
        t.in_contact[1], t.in_contact[2], static_cast<int>(out.trace_anchored[0]),
        static_cast<int>(out.trace_anchored[2]), t.pitch_rad / kDeg, out.body_pitch_rad / kDeg,
        t.roll_rad / kDeg, out.body_roll_rad / kDeg, t.yaw_rad / kDeg);
    const Eigen::Vector3d v_H = sim::VelocityOfOInLevelHeading(t);
    std::printf(
        "t %.3f x %.3f | g true %6.1f %6.1f %6.1f est %6.1f %6.1f %6.1f | a1 %5.1f/%5.1f | v true %.3f "
        "%.3f est %.3f %.3f in %.3f %.3f | slip true %.3f %.3f %.3f est %.3f %.3f %.3f %d%d%d | cmd %.2f "
        "%.2f %.2f\n",
        t.time_s, t.course_x_m, g_true[0] / kDeg, g_true[1] / kDeg, g_true[2] / kDeg, g_est[0] / kDeg,
        g_est[1] / kDeg, g_est[2] / kDeg, out.front.alpha_rad / kDeg, t.config.front.alpha_rad / kDeg,
        v_H.x(), v_H.z(), out.v_O_H_mps[0], out.v_O_H_mps[1], out.v_inertial_H_mps[0],
        out.v_inertial_H_mps[1], t.slip[0].longitudinal_mps, t.slip[1].longitudinal_mps,
        t.slip[2].longitudinal_mps, out.slip_mps[0], out.slip_mps[1], out.slip_mps[2], out.slipping[0],
        out.slipping[1], out.slipping[2], rates_(2), rates_(0), rates_(4));
  }

  // The elevation of axle midpoint j's displacement over this frame.
  [[nodiscard]] double DisplacementElevationRad(const sim::GroundTruth& t, std::size_t j) const {
    const Eigen::Vector3d d = t.p_WC[j] - p_WC_prev_[j];
    return std::atan2(d.z(), d.head<2>().norm());
  }

  // Per pod, the contact angle of a pod moving along the axle's displacement over this
  // frame, and its angle to the truth's, whose tangent is the path's at the frame's end
  // (LoopResult::max_frame_turn_pod_deg). Where the axle did not move there is no
  // direction to compare: the truth stands in and the turn is zero.
  struct FrameDirections {
    PodAngles gamma_along_displacement{};
    PodAngles turn{};
  };
  [[nodiscard]] FrameDirections FrameDirectionsOf(const sim::GroundTruth& t, const PodAngles& g_true) const {
    FrameDirections f;
    f.gamma_along_displacement = g_true;
    for (std::size_t j = 0; j < 3; ++j) {
      if ((t.p_WC[j] - p_WC_prev_[j]).norm() < 1e-5) continue;
      const double elev = std::asin(std::clamp(t.R_WP[j](2, 0), -1.0, 1.0));
      f.gamma_along_displacement[j] = elev - DisplacementElevationRad(t, j);
      f.turn[j] = std::abs(Wrap(f.gamma_along_displacement[j] - g_true[j]));
    }
    return f;
  }

  // The joint-angle errors, the in-contact gamma errors (not within 0.1 s of a new
  // contact), the same against the nearer of the truth and the frame's displacement,
  // and the sigma calibration of this sample.
  void ScoreAngles(const sim::GroundTruth& t, const EstimatorOutput& out, const PodAngles& g_true,
                   const PodAngles& g_est, const FrameDirections& frame, bool sample_missed) {
    for (int j = 1; j <= 2; ++j) {
      se_a_ += std::pow((out.pod(j).alpha_rad - t.config.end_pod(j).alpha_rad) / kDeg, 2);
      se_b_ += std::pow((out.pod(j).beta_rad - t.config.end_pod(j).beta_rad) / kDeg, 2);
      ++n_ab_;
    }
    double worst_err_deg = 0.0;
    bool scored = false;
    for (std::size_t j = 0; j < 3; ++j) {
      if (!t.in_contact[j]) continue;
      if (jump_time_[j] >= 0.0 && t.time_s - jump_time_[j] < 0.1) {
        ++r_.gamma_excluded;
        continue;
      }
      const double e = Wrap(g_est[j] - g_true[j]) / kDeg;
      se_g_ += e * e;
      se_pod_[j] += e * e;
      ++r_.gamma_pod_samples[j];
      r_.max_gamma_pod_deg[j] = std::max(r_.max_gamma_pod_deg[j], std::abs(e));
      r_.max_frame_turn_pod_deg[j] = std::max(r_.max_frame_turn_pod_deg[j], frame.turn[j] / kDeg);
      const double e_displacement = Wrap(g_est[j] - frame.gamma_along_displacement[j]) / kDeg;
      r_.max_gamma_frame_limited_pod_deg[j] =
          std::max(r_.max_gamma_frame_limited_pod_deg[j], std::min(std::abs(e), std::abs(e_displacement)));
      if (std::abs(e) > r_.max_gamma_deg) {
        r_.max_gamma_deg = std::abs(e);
        r_.max_gamma_time_s = t.time_s;
      }
      ++r_.gamma_samples;
      worst_err_deg = std::max(worst_err_deg, std::abs(e));
      scored = true;
    }
    Calibrate(t, out, scored, worst_err_deg, sample_missed);
  }

  void Calibrate(const sim::GroundTruth& t, const EstimatorOutput& out, bool scored, double worst_err_deg,
                 bool sample_missed) {
    Calibration& c = r_.calibration;
    const double sigma_deg =
        std::max({out.gamma_sigma_rad[0], out.gamma_sigma_rad[1], out.gamma_sigma_rad[2]}) / kDeg;
    const bool large = scored && worst_err_deg > kLargeErrorDeg;
    const bool moving = t.v_WO_B.norm() > 0.05;
    if (scored) ++(large ? c.large : c.small);
    if (scored && !large && moving) ++c.moving;
    if (sample_missed) ++c.missed;
    if (large && worst_err_deg <= 2.0 * sigma_deg) ++c.large_within_2sigma;
    for (std::size_t i = 0; i < kSigmaThresholdsDeg.size(); ++i) {
      if (sigma_deg <= kSigmaThresholdsDeg[i]) continue;
      if (scored) ++(large ? c.large_above[i] : c.small_above[i]);
      if (scored && !large && moving) ++c.moving_above[i];
      if (sample_missed) ++c.missed_above[i];
    }
  }

  LoopResult Finish() {
    r_.rms_alpha_deg = std::sqrt(se_a_ / std::max(1, n_ab_));
    r_.rms_beta_deg = std::sqrt(se_b_ / std::max(1, n_ab_));
    r_.rms_gamma_deg = std::sqrt(se_g_ / std::max(1, r_.gamma_samples));
    for (std::size_t j = 0; j < 3; ++j) {
      r_.rms_gamma_pod_deg[j] = std::sqrt(se_pod_[j] / std::max(1, r_.gamma_pod_samples[j]));
      if (recovering_[j]) ++r_.unrecovered_contacts;
    }
    r_.final_course_x_m = sim_.Truth().course_x_m - x0_;
    r_.time_s = sim_.Truth().time_s;
    r_.reached_end = sim_.Truth().course_x_m >= run_.x_end_m;
    return r_;
  }

  // The estimator inside the vehicle's source, whose every output the scores read.
  [[nodiscard]] const Estimator& Est() const { return source_->inner().estimator(); }

  const LoopRun& run_;
  const vehicle::VehicleConfig vc_;
  sim::Simulator sim_;
  const model::Geometry& g_;  ///< what the vehicle believes (the model's geometry)
  control::WheelShaper shaper_{control::WheelShaperOptions{}};
  model::ModelOptions model_options_;
  const double x0_;
  ManualClock clock_;
  std::unique_ptr<HarnessSource> pending_source_;  ///< until cycle_ owns it
  HarnessSource* source_;
  vehicle::VehicleCycle cycle_;
  const double period_s_;
  const int substeps_;
  std::vector<hw::SensorFrame> frames_ = std::vector<hw::SensorFrame>(1);
  std::uint64_t seq_ = 0;
  bool last_uncertain_ = false;
  LoopResult r_;
  double se_a_ = 0.0;
  double se_b_ = 0.0;
  double se_g_ = 0.0;
  int n_ab_ = 0;
  std::array<double, 3> jump_time_{-1.0, -1.0, -1.0};
  std::array<double, 3> se_pod_{};
  std::array<bool, 3> recovering_{false, false, false};
  std::array<bool, 3> was_in_contact_{true, true, true};
  model::WheelRates last_rates_ = model::WheelRates::Zero();
  double v_cmd_ = 0.0;
  double w_cmd_ = 0.0;
  model::WheelRates rates_ = model::WheelRates::Zero();
  bool degraded_uncertain_ = false;
  // The previous sample's axle midpoints (the frame's displacement, scored and printed)
  // and rear alpha (printed).
  std::array<Eigen::Vector3d, 3> p_WC_prev_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                            Eigen::Vector3d::Zero()};
  double trace_a2_prev_ = 0.0;
};

}  // namespace

const vehicle::VehicleConfig& ShippedVehicleSettings(const std::string& source_dir) {
  static const vehicle::VehicleConfig config = [&source_dir] {
    vehicle::VehicleConfig c;
    const Status st = vehicle::LoadVehicleConfigFile(source_dir + "/config/vehicle.toml", &c);
    if (!st.ok()) {
      std::fprintf(stderr, "config/vehicle.toml: %s\n", st.message().c_str());
      std::abort();
    }
    return c;
  }();
  return config;
}

LoopResult DriveClosedLoop(const vehicle::VehicleConfig& settings, const LoopRun& run) {
  return ClosedLoop(settings, run).Run();
}

std::string Describe(const LoopRun& run, const LoopResult& r) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%s seed %u vx %.2f wz %.2f: %.1f s, rms alpha %.3f beta %.3f gamma %.3f deg "
                "(max %.2f, %d samples, %d excluded), travelled %.3f of %.3f m, %d singular",
                run.course, run.seed, run.vx_mps, run.wz_radps, r.time_s, r.rms_alpha_deg, r.rms_beta_deg,
                r.rms_gamma_deg, r.max_gamma_deg, r.gamma_samples, r.gamma_excluded, r.travelled_m,
                r.commanded_m, r.singular_steps);
  return buf;
}

std::string Measurements(const LoopRun& run, const LoopResult& r) {
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "%-7s seed %2u: gamma rms c/f/r %5.2f %5.2f %5.2f deg, alpha %.2f beta %.2f, "
                "%d contacts worst recovery %.2f s (%d never), rates no-slip %5.1f %%, "
                "max |cmd|/2|no-slip| %.2f, max step %.2f rad/s, degraded (uncertain) %4.1f %% "
                "(%d transitions), %s at %.2f s, trace-anchored c/r %d %d of %d samples",
                run.course, run.seed, r.rms_gamma_pod_deg[0], r.rms_gamma_pod_deg[1], r.rms_gamma_pod_deg[2],
                r.rms_alpha_deg, r.rms_beta_deg, r.riser_contacts, r.worst_recovery_s, r.unrecovered_contacts,
                100.0 * r.cycles_rates_no_slip / std::max(1, r.cycles), r.max_rate_ratio,
                r.max_rate_step_radps, 100.0 * r.degraded_uncertain_samples / std::max(1, r.cycles),
                r.uncertain_transitions, r.reached_end ? "reached the end" : "DID NOT REACH THE END",
                r.time_s, r.trace_anchored_samples[0], r.trace_anchored_samples[2], r.estimator_samples);
  return buf;
}

LoopRun CourseSectionRun(const char* course, std::uint32_t seed) {
  LoopRun run;
  run.course = course;
  run.seed = seed;
  run.x_end_m = 5.5;
  run.duration_s = 30.0;
  return run;
}

LoopRun StartPhaseRun(const char* course, std::uint32_t seed, int phase) {
  LoopRun run = CourseSectionRun(course, seed);
  run.rest_s = 0.01 * phase;
  return run;
}

CourseSummary MeasureCourse(const vehicle::VehicleConfig& settings, const char* course, double duration_s,
                            LoopRun base) {
  CourseSummary sum;
  std::array<double, 20> worst_pod{};
  std::array<double, 20> no_slip{};
  std::array<double, 20> zero_tilt_deg{};
  int samples = 0;
  int degraded = 0;
  double time_sum = 0.0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    LoopRun run = base;
    run.course = course;
    run.seed = seed;
    if (!(base.x_end_m < 1e8)) run.x_end_m = 5.5;  // unless the base names its own end
    run.duration_s = duration_s;
    const LoopResult r = DriveClosedLoop(settings, run);
    std::printf("%s\n", Measurements(run, r).c_str());
    sum.control_period_s = r.control_period_s;
    sum.calibration.Add(r.calibration);
    sum.invalid_inputs += r.invalid_inputs;
    sum.inertial_restarts += r.inertial_restarts;
    sum.failed_steps += r.failed_steps;
    samples += r.cycles;
    degraded += r.degraded_uncertain_samples;
    sum.worst_degraded_share = std::max(
        sum.worst_degraded_share, static_cast<double>(r.degraded_uncertain_samples) / std::max(1, r.cycles));
    no_slip[seed - 1] = static_cast<double>(r.cycles_rates_no_slip) / std::max(1, r.cycles);
    zero_tilt_deg[seed - 1] = r.joint_zero.largest_tilt_rad * kRadToDeg;
    if (r.joint_zero.result == JointZero::Result::kNotOnOnePlane) ++sum.joint_zero_refused;
    if (r.reached_end) {
      ++sum.reached;
      time_sum += r.time_s;
      sum.worst_time_to_end_s = std::max(sum.worst_time_to_end_s, r.time_s);
    }
    for (double e : r.rms_gamma_pod_deg) sum.worst_gamma_deg = std::max(sum.worst_gamma_deg, e);
    for (std::size_t j = 0; j < 3; ++j) {
      sum.worst_sample_pod_deg[j] = std::max(sum.worst_sample_pod_deg[j], r.max_gamma_pod_deg[j]);
      sum.worst_frame_turn_pod_deg[j] =
          std::max(sum.worst_frame_turn_pod_deg[j], r.max_frame_turn_pod_deg[j]);
      sum.worst_frame_limited_pod_deg[j] =
          std::max(sum.worst_frame_limited_pod_deg[j], r.max_gamma_frame_limited_pod_deg[j]);
      sum.fewest_pod_samples = std::min(sum.fewest_pod_samples, r.gamma_pod_samples[j]);
    }
    sum.worst_progress = std::min(sum.worst_progress, r.final_course_x_m / std::max(1e-3, r.commanded_m));
    worst_pod[seed - 1] = *std::max_element(r.rms_gamma_pod_deg.begin(), r.rms_gamma_pod_deg.end());
    sum.worst_alpha_beta_deg = std::max({sum.worst_alpha_beta_deg, r.rms_alpha_deg, r.rms_beta_deg});
    sum.worst_recovery_s = std::max(sum.worst_recovery_s, r.worst_recovery_s);
    sum.worst_no_slip_share = std::min(sum.worst_no_slip_share,
                                       static_cast<double>(r.cycles_rates_no_slip) / std::max(1, r.cycles));
    sum.worst_rate_ratio = std::max(sum.worst_rate_ratio, r.max_rate_ratio);
    if (r.max_rate_ratio <= 1.0) ++sum.seeds_rate_ratio_ok;
    sum.worst_rate_step_radps = std::max(sum.worst_rate_step_radps, r.max_rate_step_radps);
  }
  std::sort(worst_pod.begin(), worst_pod.end());
  sum.median_worst_pod_gamma_deg = 0.5 * (worst_pod[9] + worst_pod[10]);
  std::sort(no_slip.begin(), no_slip.end());
  sum.median_no_slip_share = 0.5 * (no_slip[9] + no_slip[10]);
  std::sort(zero_tilt_deg.begin(), zero_tilt_deg.end());
  sum.median_joint_zero_tilt_deg = 0.5 * (zero_tilt_deg[9] + zero_tilt_deg[10]);
  sum.worst_joint_zero_tilt_deg = zero_tilt_deg[19];
  sum.degraded_share = static_cast<double>(degraded) / std::max(1, samples);
  sum.mean_time_to_end_s = sum.reached > 0 ? time_sum / sum.reached : 0.0;
  std::printf("%s: median worst-pod gamma %.2f deg, median no-slip %.1f %%\n", course,
              sum.median_worst_pod_gamma_deg, 100.0 * sum.median_no_slip_share);
  std::printf(
      "%s: degraded on an uncertain estimate %.1f %% of the time (worst seed %.1f %%); time to the end "
      "mean %.2f s, worst %.2f s\n",
      course, 100.0 * sum.degraded_share, 100.0 * sum.worst_degraded_share, sum.mean_time_to_end_s,
      sum.worst_time_to_end_s);
  PrintCalibration(course, sum.calibration);
  std::printf(
      "%s: the joints' zero at start: the pods' tilt against the body median %.2f deg, worst seed %.2f deg, "
      "refused in %d of 20\n",
      course, sum.median_joint_zero_tilt_deg, sum.worst_joint_zero_tilt_deg, sum.joint_zero_refused);
  std::printf(
      "%s: worst in-contact sample c/f/r %.2f %.2f %.2f deg; fewest samples of a pod %d; worst progress "
      "%.3f of the commanded distance\n",
      course, sum.worst_sample_pod_deg[0], sum.worst_sample_pod_deg[1], sum.worst_sample_pod_deg[2],
      sum.fewest_pod_samples, sum.worst_progress);
  std::printf(
      "%s: the path's turn within a frame (tangent at its end against the axle's displacement) c/f/r "
      "%.2f %.2f %.2f deg; worst sample against the nearer of the truth and the frame's "
      "displacement c/f/r %.2f %.2f %.2f deg\n",
      course, sum.worst_frame_turn_pod_deg[0], sum.worst_frame_turn_pod_deg[1],
      sum.worst_frame_turn_pod_deg[2], sum.worst_frame_limited_pod_deg[0], sum.worst_frame_limited_pod_deg[1],
      sum.worst_frame_limited_pod_deg[2]);
  std::printf(
      "%s: reached %d of 20; worst gamma %.2f deg, alpha/beta %.2f deg, recovery %.2f s, "
      "rates no-slip %.1f %%, max |cmd|/2|no-slip| %.2f\n",
      course, sum.reached, sum.worst_gamma_deg, sum.worst_alpha_beta_deg, sum.worst_recovery_s,
      100.0 * sum.worst_no_slip_share, sum.worst_rate_ratio);
  return sum;
}

}  // namespace rover::estimator::closed_loop
