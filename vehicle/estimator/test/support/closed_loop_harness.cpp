// The in-process closed loop: see closed_loop_harness.hpp.
#include "closed_loop_harness.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/control/wheel_shaper.hpp"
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

// The estimator the harness owns (so that it can read every output) as the vehicle's
// configuration source, filled like the vehicle's EstimatorSource; with `truth` the
// model runs on the simulator's true configuration instead (the estimator watching).
class HarnessSource final : public vehicle::ConfigurationSource {
 public:
  HarnessSource(Estimator* est, const sim::GroundTruth* truth) : est_(est), truth_(truth) {}
  void Update(const hw::SensorFrame& frame) override {
    estimate_ = vehicle::ToConfigurationEstimate(est_->Update(frame));
    if (truth_ != nullptr) {
      estimate_.config = truth_->config;
      estimate_.gamma_sigma_rad = {0.0, 0.0, 0.0};
    }
  }
  [[nodiscard]] const vehicle::ConfigurationEstimate& Estimate() const override { return estimate_; }

 private:
  Estimator* est_;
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

}  // namespace

LoopResult DriveClosedLoop(const vehicle::VehicleConfig& settings, const LoopRun& run) {
  sim::SimOptions so;
  so.course = sim::BuiltinCourse(run.course).value();
  so.seed = run.seed;
  so.joint_encoders_enabled = false;
  so.sensor_noise = true;
  if (run.legacy_imu) {
    so.imu.motion_acceleration = false;
    so.imu.gyro_noise_density_radps_rthz = 3.0e-4;
    so.imu.accel_noise_density_mps2_rthz = 1.5e-3;
    so.imu.gyro_bias_walk_radps_rts = 0.0;
    so.imu.accel_bias_walk_mps2_rts = 0.0;
  }
  sim::Simulator sim(so);
  const model::Geometry& g = sim.Options().geometry;
  EstimatorOptions eo;
  eo.geometry = g;
  eo.use_joint_encoders = false;
  eo.gamma_common_sigma_mps = run.common_sigma_mps;
  eo.gamma_level_time_constant_s = run.level_time_constant_s;
  eo.inertial_velocity = run.inertial;
  eo.terrain_trace = run.terrain_trace;
  if (run.legacy_imu) {
    eo.tilt_motion_model = false;
    eo.gyro_noise_density_radps_rthz = 3.0e-4;
    eo.accel_noise_density_mps2_rthz = 1.5e-3;
  }
  Estimator est(eo);
  control::WheelShaper shaper{control::WheelShaperOptions{}};
  model::ModelOptions model_options;
  if (run.shaped) model_options.b_damping = kVehicleBDamping;
  const double x0 = sim.Truth().course_x_m;

  // The vehicle's control step with its settings; the simulator geometry is the same
  // (config/vehicle.toml [geometry] are the model's defaults).
  vehicle::VehicleConfig vc = settings;
  vc.geometry = g;
  if (!std::isnan(run.uncertain_enter_deg)) vc.estimate_uncertain_enter_rad = run.uncertain_enter_deg * kDeg;
  if (!std::isnan(run.uncertain_exit_deg)) vc.estimate_uncertain_exit_rad = run.uncertain_exit_deg * kDeg;
  if (!std::isnan(run.uncertain_scale)) vc.control.uncertain_limit_scale = run.uncertain_scale;
  ManualClock clock;
  vehicle::VehicleCycle cycle(
      vc, clock, std::make_unique<HarnessSource>(&est, run.model_on_truth ? &sim.Truth() : nullptr));
  const double period_s = run.vehicle_cycle ? 1.0 / vc.loop_rate_hz : kDt;
  // The simulator steps at the sensor rate (config sim.rate_hz, 200 Hz): two frames per
  // 100 Hz vehicle cycle, as SimPlant splits the vehicle's period.
  const int substeps =
      run.vehicle_cycle ? std::max(1, static_cast<int>(std::lround(vc.sim.rate_hz / vc.loop_rate_hz))) : 1;
  std::vector<hw::SensorFrame> frames(1);
  std::uint64_t seq = 0;
  bool last_uncertain = false;

  LoopResult r;
  r.control_period_s = period_s;
  double se_a = 0.0;
  double se_b = 0.0;
  double se_g = 0.0;
  int n_ab = 0;
  std::array<double, 3> jump_time{-1.0, -1.0, -1.0};
  std::array<double, 3> se_pod{};
  std::array<bool, 3> recovering{false, false, false};
  model::WheelRates last_rates = model::WheelRates::Zero();
  if (run.vehicle_cycle) {
    frames[0] = sim.LatestSensors();
    cycle.Observe(frames);
  } else {
    est.Update(sim.LatestSensors());
  }
  double v_cmd = 0.0;
  double w_cmd = 0.0;
  model::WheelRates rates = model::WheelRates::Zero();
  bool degraded_uncertain = false;
  // The previous sample's wheel centres and rear alpha, for the printed time series.
  std::array<Eigen::Vector3d, 3> trace_p_prev{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                              Eigen::Vector3d::Zero()};
  double trace_a2_prev = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const sim::GroundTruth& t0 = sim.Truth();
    if (t0.time_s >= run.duration_s - 1e-9 || t0.course_x_m >= run.x_end_m) break;
    std::array<double, 3> last_gamma{t0.config.gamma0_rad, t0.config.front.gamma_rad,
                                     t0.config.rear.gamma_rad};
    if (run.vehicle_cycle) {
      if (k % substeps == 0) {
        // One vehicle cycle: a fresh operator command, the controller, the inverse model
        // on the estimate, the gates and the wheel shaping.
        control::BodyTwistCommand c;
        c.vehicle_id = vc.vehicle_id;
        c.operator_id = "closed-loop-harness";
        c.seq = ++seq;
        c.stamp_ns = clock.WallNs();
        const bool resting = t0.time_s < run.rest_s;
        c.twist[model::kVx] = resting ? 0.0 : run.vx_mps;
        c.twist[model::kWz] = resting ? 0.0 : run.wz_radps;
        c.enable = true;
        cycle.controller().OnCommand(c);
        clock.AdvanceS(period_s);
        const vehicle::CycleOutput& co = cycle.Compute(period_s, hw::Health::Ok());
        if (co.inverse.invalid_input) ++r.invalid_inputs;
        if (co.inverse.singular) ++r.singular_steps;
        rates = co.wheels_enabled ? co.wheel_command_radps : model::WheelRates::Zero();
        v_cmd = co.control.limited[model::kVx];
        degraded_uncertain = co.control.mode == control::Mode::kDegraded && co.estimate_uncertain;
        if (co.estimate_uncertain != last_uncertain) ++r.uncertain_transitions;
        last_uncertain = co.estimate_uncertain;
      }
    } else {
      // Accel-limited ramp of both components, like the vehicle's controller.
      const double dv = kAccelMps2 * kDt;
      v_cmd = std::clamp(run.vx_mps, v_cmd - dv, v_cmd + dv);
      w_cmd = std::clamp(run.wz_radps, w_cmd - dv, w_cmd + dv);
      const EstimatorOutput& prev = est.Output();
      rates = model::WheelRates::Zero();
      if (prev.initialized) {
        const model::Configuration& used = run.model_on_truth ? t0.config : prev.configuration;
        const model::Twist V_cmd(Eigen::Vector3d(0.0, 0.0, w_cmd), Eigen::Vector3d(v_cmd, 0.0, 0.0));
        const model::Twist V = run.along_ground ? model::AlongCentralGround(used, V_cmd) : V_cmd;
        const model::InverseResult inv =
            model::InverseVelocity(g, used, V, g.wheel_rate_limit_radps, model_options);
        if (inv.invalid_input) ++r.invalid_inputs;
        if (inv.singular) ++r.singular_steps;
        rates = run.shaped ? model::WheelRates(
                                 shaper.Step(inv.wheel_rates_radps, inv.singular, inv.b_min_abs, true, kDt))
                           : inv.wheel_rates_radps;
      }
    }
    if (degraded_uncertain) ++r.degraded_uncertain_samples;
    if (sim.Step(rates, period_s / substeps) != sim::StepStatus::kOk) ++r.failed_steps;
    bool sample_missed = false;
    {
      // The rates that would have rolled without slip for the motion that happened:
      // the command plus each pod's longitudinal slip speed over the wheel radius.
      const sim::GroundTruth& ts = sim.Truth();
      const int wheel_pod[6] = {1, 1, 0, 0, 2, 2};
      bool ok = true;
      double max_ns = 0.0;
      double max_cmd = 0.0;
      for (int i = 0; i < 6; ++i) {
        const double ns =
            rates(i) + ts.slip[static_cast<std::size_t>(wheel_pod[i])].longitudinal_mps / g.wheel_radius_m;
        if (std::abs(rates(i) - ns) > std::max(0.05, 0.05 * std::abs(ns))) ok = false;
        max_ns = std::max(max_ns, std::abs(ns));
        max_cmd = std::max(max_cmd, std::abs(rates(i)));
        r.max_rate_step_radps = std::max(r.max_rate_step_radps, std::abs(rates(i) - last_rates(i)));
      }
      last_rates = rates;
      ++r.cycles;
      if (ok) ++r.cycles_rates_no_slip;
      sample_missed = !ok;
      r.max_rate_ratio = std::max(r.max_rate_ratio, max_cmd / std::max(0.1, 2.0 * max_ns));
    }
    r.commanded_m += v_cmd * (period_s / substeps);
    const sim::GroundTruth& t = sim.Truth();
    r.travelled_m += t.v_WO_B.x() * (period_s / substeps);
    if (run.vehicle_cycle) {
      frames[0] = sim.LatestSensors();
      cycle.Observe(frames);
    } else {
      est.Update(sim.LatestSensors());
    }
    const EstimatorOutput& out = est.Output();
    ++r.estimator_samples;
    for (std::size_t j = 0; j < 3; ++j) r.trace_anchored_samples[j] += out.trace_anchored[j] ? 1 : 0;
    const std::array<double, 3> g_true{t.config.gamma0_rad, t.config.front.gamma_rad,
                                       t.config.rear.gamma_rad};
    const std::array<double, 3> g_est{out.gamma0_rad, out.front.gamma_rad, out.rear.gamma_rad};
    for (std::size_t j = 0; j < 3; ++j) {
      if (std::abs(g_true[j] - last_gamma[j]) > 20.0 * kDeg) {
        if (recovering[j]) ++r.unrecovered_contacts;  // a new jump before recovery
        jump_time[j] = t.time_s;
        recovering[j] = true;
        ++r.riser_contacts;
      }
      if (recovering[j] && std::abs(Wrap(g_est[j] - g_true[j])) < 10.0 * kDeg) {
        recovering[j] = false;
        r.worst_recovery_s = std::max(r.worst_recovery_s, t.time_s - jump_time[j]);
      }
    }
    if (t.time_s >= run.trace_t0_s && t.time_s <= run.trace_t1_s) {
      std::printf(
          "   C dir true %6.1f %6.1f %6.1f | rear alpha rate est %6.3f true %6.3f | contact %d%d%d\n",
          std::atan2((t.p_WC[0] - trace_p_prev[0]).z(), (t.p_WC[0] - trace_p_prev[0]).head<2>().norm()) /
              kDeg,
          std::atan2((t.p_WC[1] - trace_p_prev[1]).z(), (t.p_WC[1] - trace_p_prev[1]).head<2>().norm()) /
              kDeg,
          std::atan2((t.p_WC[2] - trace_p_prev[2]).z(), (t.p_WC[2] - trace_p_prev[2]).head<2>().norm()) /
              kDeg,
          out.rear.alpha_rate_radps, (t.config.rear.alpha_rad - trace_a2_prev) / kDt, t.in_contact[0],
          t.in_contact[1], t.in_contact[2]);
    }
    trace_p_prev = t.p_WC;
    trace_a2_prev = t.config.rear.alpha_rad;
    if (t.time_s >= run.trace_t0_s && t.time_s <= run.trace_t1_s) {
      const Eigen::Matrix3d R_HW = Eigen::AngleAxisd(-t.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Vector3d v_H = R_HW * t.X_WB.linear() * t.v_WO_B;
      std::printf(
          "t %.3f x %.3f | g true %6.1f %6.1f %6.1f est %6.1f %6.1f %6.1f | a1 %5.1f/%5.1f | v true %.3f "
          "%.3f est %.3f %.3f in %.3f %.3f | slip true %.3f %.3f %.3f est %.3f %.3f %.3f %d%d%d | cmd %.2f "
          "%.2f %.2f\n",
          t.time_s, t.course_x_m, g_true[0] / kDeg, g_true[1] / kDeg, g_true[2] / kDeg, g_est[0] / kDeg,
          g_est[1] / kDeg, g_est[2] / kDeg, out.front.alpha_rad / kDeg, t.config.front.alpha_rad / kDeg,
          v_H.x(), v_H.z(), out.v_O_H_mps[0], out.v_O_H_mps[1], out.v_inertial_H_mps[0],
          out.v_inertial_H_mps[1], t.slip[0].longitudinal_mps, t.slip[1].longitudinal_mps,
          t.slip[2].longitudinal_mps, out.slip_mps[0], out.slip_mps[1], out.slip_mps[2], out.slipping[0],
          out.slipping[1], out.slipping[2], rates(2), rates(0), rates(4));
    }
    for (int j = 1; j <= 2; ++j) {
      se_a += std::pow((out.pod(j).alpha_rad - t.config.end_pod(j).alpha_rad) / kDeg, 2);
      se_b += std::pow((out.pod(j).beta_rad - t.config.end_pod(j).beta_rad) / kDeg, 2);
      ++n_ab;
    }
    double worst_err_deg = 0.0;
    bool scored = false;
    for (std::size_t j = 0; j < 3; ++j) {
      if (!t.in_contact[j]) continue;
      if (jump_time[j] >= 0.0 && t.time_s - jump_time[j] < 0.1) {
        ++r.gamma_excluded;
        continue;
      }
      const double e = Wrap(g_est[j] - g_true[j]) / kDeg;
      se_g += e * e;
      se_pod[j] += e * e;
      ++r.gamma_pod_samples[j];
      r.max_gamma_pod_deg[j] = std::max(r.max_gamma_pod_deg[j], std::abs(e));
      if (std::abs(e) > r.max_gamma_deg) {
        r.max_gamma_deg = std::abs(e);
        r.max_gamma_time_s = t.time_s;
      }
      ++r.gamma_samples;
      worst_err_deg = std::max(worst_err_deg, std::abs(e));
      scored = true;
    }
    {
      Calibration& c = r.calibration;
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
  }
  r.rms_alpha_deg = std::sqrt(se_a / std::max(1, n_ab));
  r.rms_beta_deg = std::sqrt(se_b / std::max(1, n_ab));
  r.rms_gamma_deg = std::sqrt(se_g / std::max(1, r.gamma_samples));
  for (std::size_t j = 0; j < 3; ++j) {
    r.rms_gamma_pod_deg[j] = std::sqrt(se_pod[j] / std::max(1, r.gamma_pod_samples[j]));
    if (recovering[j]) ++r.unrecovered_contacts;
  }
  r.final_course_x_m = sim.Truth().course_x_m - x0;
  r.time_s = sim.Truth().time_s;
  r.reached_end = sim.Truth().course_x_m >= run.x_end_m;
  return r;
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

LoopRun StartPhaseRun(const char* course, std::uint32_t seed, int phase) {
  LoopRun run;
  run.course = course;
  run.seed = seed;
  run.x_end_m = 5.5;
  run.duration_s = 30.0;
  run.rest_s = 0.01 * phase;
  return run;
}

CourseSummary MeasureCourse(const vehicle::VehicleConfig& settings, const char* course, double duration_s,
                            LoopRun base) {
  CourseSummary sum;
  std::array<double, 20> worst_pod{};
  std::array<double, 20> no_slip{};
  int samples = 0;
  int degraded = 0;
  double time_sum = 0.0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    LoopRun run = base;
    run.course = course;
    run.seed = seed;
    run.x_end_m = 5.5;
    run.duration_s = duration_s;
    const LoopResult r = DriveClosedLoop(settings, run);
    std::printf("%s\n", Measurements(run, r).c_str());
    sum.control_period_s = r.control_period_s;
    sum.calibration.Add(r.calibration);
    sum.invalid_inputs += r.invalid_inputs;
    sum.failed_steps += r.failed_steps;
    samples += r.cycles;
    degraded += r.degraded_uncertain_samples;
    sum.worst_degraded_share = std::max(
        sum.worst_degraded_share, static_cast<double>(r.degraded_uncertain_samples) / std::max(1, r.cycles));
    no_slip[seed - 1] = static_cast<double>(r.cycles_rates_no_slip) / std::max(1, r.cycles);
    if (r.reached_end) {
      ++sum.reached;
      time_sum += r.time_s;
      sum.worst_time_to_end_s = std::max(sum.worst_time_to_end_s, r.time_s);
    }
    for (double e : r.rms_gamma_pod_deg) sum.worst_gamma_deg = std::max(sum.worst_gamma_deg, e);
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
      "%s: reached %d of 20; worst gamma %.2f deg, alpha/beta %.2f deg, recovery %.2f s, "
      "rates no-slip %.1f %%, max |cmd|/2|no-slip| %.2f\n",
      course, sum.reached, sum.worst_gamma_deg, sum.worst_alpha_beta_deg, sum.worst_recovery_s,
      100.0 * sum.worst_no_slip_share, sum.worst_rate_ratio);
  return sum;
}

}  // namespace rover::estimator::closed_loop
