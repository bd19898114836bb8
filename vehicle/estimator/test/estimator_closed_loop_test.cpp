// The estimator in CLOSED LOOP, as the real vehicle runs it: every control cycle the
// vehicle's own control step (rover::vehicle::VehicleCycle: the controller with its
// limits and degraded modes, the inverse model on the ESTIMATED configuration, the wheel
// shaping) with the vehicle's settings (config/vehicle.toml) computes the wheel rates, so
// an estimate error shows up in the wheel rates, the plant slips or deforms, and that
// motion feeds back into the estimator. Starts from rest, joint encoders disabled, sensor
// noise on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "rover/common/clock.hpp"
#include "rover/control/wheel_shaper.hpp"
#include "rover/estimator/estimator.hpp"
#include "rover/model/model.hpp"
#include "rover/sim/simulator.hpp"
#include "rover/common/units.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"
#include "rover/vehicle/estimator_source.hpp"

namespace rover::estimator {
namespace {

using rover::kPi;
constexpr double kDeg = rover::kDegToRad;
constexpr double kDt = 0.005;       // the sensor rate (200 Hz)
constexpr double kAccelMps2 = 0.8;  // the vehicle controller's acceleration limit
// The vehicle's observer settings (config/vehicle.toml [estimator]).
constexpr double kVehicleCommonSigmaMps = 0.1;
constexpr double kVehicleLevelTimeConstantS = 1.5;
constexpr double kVehicleBDamping = 0.1;  // [command] inverse_b_damping

// The vehicle's settings as shipped: config/vehicle.toml over the defaults.
const vehicle::VehicleConfig& VehicleSettings() {
  static const vehicle::VehicleConfig config = [] {
    vehicle::VehicleConfig c;
    const Status st =
        vehicle::LoadVehicleConfigFile(std::string(ROVER_SOURCE_DIR) + "/config/vehicle.toml", &c);
    if (!st.ok()) {
      std::fprintf(stderr, "config/vehicle.toml: %s\n", st.message().c_str());
      std::abort();
    }
    return c;
  }();
  return config;
}

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

struct LoopRun {
  const char* course = "flat";
  std::uint32_t seed = 1;
  double vx_mps = 0.3;
  double wz_radps = 0.0;
  double duration_s = 1e9;  ///< stop after this time ...
  double x_end_m = 1e9;     ///< ... or when O passes this course position
  /// Observer tuning (EstimatorOptions): the vehicle's, as every run here uses them.
  double common_sigma_mps = kVehicleCommonSigmaMps;
  double level_time_constant_s = kVehicleLevelTimeConstantS;
  /// The model runs on the simulator's TRUE configuration instead of the estimate: the
  /// vehicle's control law with perfect knowledge, the estimator only observing.
  bool model_on_truth = false;
  /// true (default): the vehicle's own control step (VehicleCycle) at the vehicle's loop
  /// rate with config/vehicle.toml. false: the control law reimplemented in this harness
  /// at the 200 Hz sensor rate (accel-limited ramp, inverse model, wheel shaper), for
  /// the variants the vehicle cannot express (body-frame forward, unshaped rates).
  bool vehicle_cycle = true;
  /// Lay the commanded forward velocity onto the central pod's ground first
  /// (model::AlongCentralGround), as the vehicle does; false: body-frame forward.
  /// (vehicle_cycle = false only.)
  bool along_ground = true;
  /// The vehicle's wheel-command shaping (rover::control::WheelShaper: acceleration
  /// limit) and damped inverse (config/vehicle.toml [command]); false: raw rates.
  /// (vehicle_cycle = false only.)
  bool shaped = true;
  /// Degraded mode on an uncertain estimate (vehicle_cycle only): NaN = the vehicle's
  /// configured thresholds and scale; otherwise these [deg] (enter 0 = off) and scale.
  double uncertain_enter_deg = kUnset;
  double uncertain_exit_deg = kUnset;
  double uncertain_scale = kUnset;
  /// EstimatorOptions::inertial_velocity.
  bool inertial = EstimatorOptions{}.inertial_velocity;
  /// The simulator's gravity-only IMU model (gravity-only accelerometers,
  /// constant biases) and the estimator's gravity-only tilt model: the scenario some
  /// tests' targets are set for. Default: the BMI088 with motion acceleration.
  bool legacy_imu = false;
  /// EstimatorOptions::terrain_trace.
  bool terrain_trace = EstimatorOptions{}.terrain_trace;
  /// Print a time series (t, truth and estimate) between these times.
  double trace_t0_s = 1e9;
  double trace_t1_s = -1.0;
  /// Stand still (zero command) for this long before driving.
  double rest_s = 0.0;
};

// Calibration of the reported gamma sigma against the actual error (per sample, the
// largest over the pods of each, as the vehicle's degraded mode uses the largest sigma):
// for each sigma threshold, how many samples exceed it among those with a large error
// (|error| > kLargeErrorDeg) and among the others, and among the cycles whose commands
// missed the no-slip rates.
constexpr std::array<double, 8> kSigmaThresholdsDeg{2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 15.0};
constexpr double kLargeErrorDeg = 3.0;
struct Calibration {
  int large = 0;  ///< samples with the largest pod error above kLargeErrorDeg
  int small = 0;
  int moving = 0;               ///< small-error samples while the body moves faster than 0.05 m/s
  int missed = 0;               ///< samples whose commands missed the no-slip rates
  int large_within_2sigma = 0;  ///< large-error samples whose error is within 2 sigma
  std::array<int, kSigmaThresholdsDeg.size()> large_above{};
  std::array<int, kSigmaThresholdsDeg.size()> small_above{};
  std::array<int, kSigmaThresholdsDeg.size()> moving_above{};
  std::array<int, kSigmaThresholdsDeg.size()> missed_above{};
  void Add(const Calibration& o) {
    large += o.large;
    small += o.small;
    moving += o.moving;
    missed += o.missed;
    large_within_2sigma += o.large_within_2sigma;
    for (std::size_t i = 0; i < kSigmaThresholdsDeg.size(); ++i) {
      large_above[i] += o.large_above[i];
      small_above[i] += o.small_above[i];
      moving_above[i] += o.moving_above[i];
      missed_above[i] += o.missed_above[i];
    }
  }
};

struct LoopResult {
  double rms_alpha_deg = 0.0;
  double rms_beta_deg = 0.0;
  double rms_gamma_deg = 0.0;
  double max_gamma_deg = 0.0;
  double max_gamma_time_s = 0.0;              ///< when max_gamma_deg happened
  std::array<double, 3> max_gamma_pod_deg{};  ///< per pod [central, front, rear]
  int gamma_samples = 0;
  int gamma_excluded = 0;
  double commanded_m = 0.0;  ///< integral of the (ramped) commanded vx
  double travelled_m = 0.0;  ///< integral of the body's true forward speed v_WO_B.x
  double final_course_x_m = 0.0;
  double time_s = 0.0;
  int singular_steps = 0;
  bool reached_end = false;  ///< O passed x_end_m
  // The closed-loop measurements (MeasureCourse prints them per course and seed).
  std::array<double, 3> rms_gamma_pod_deg{};  ///< [central, front, rear], same samples
  std::array<int, 3> gamma_pod_samples{};
  int riser_contacts = 0;         ///< truth jumps > 20 deg (all pods)
  double worst_recovery_s = 0.0;  ///< longest time from a jump to |error| < 10 deg
  int unrecovered_contacts = 0;   ///< jumps after which the error never went below 10 deg
  int cycles = 0;
  int cycles_rates_no_slip = 0;                 ///< every wheel within 0.05 rad/s or 5 % of no-slip
  double max_rate_ratio = 0.0;                  ///< max |cmd| / (2 max |no-slip|) (floor 0.1 rad/s)
  double max_rate_step_radps = 0.0;             ///< largest change of one wheel's command per cycle
  double control_period_s = kDt;                ///< the period the commands change at
  int degraded_uncertain_samples = 0;           ///< samples driven degraded on an uncertain estimate
  int uncertain_transitions = 0;                ///< changes of the vehicle's uncertain flag
  std::array<int, 3> trace_anchored_samples{};  ///< per pod: estimator samples the terrain trace held it
  int estimator_samples = 0;
  Calibration calibration;
};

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

// Scores like estimator_test.cpp's Drive(): gamma while the pod is in contact, except
// within 0.1 s after its true value jumped by more than 20 deg in one step (a wheel
// meeting a riser touches two faces at once: gamma is set-valued there).
LoopResult DriveClosedLoop(const LoopRun& run) {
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
  vehicle::VehicleConfig vc = VehicleSettings();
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
        EXPECT_FALSE(co.inverse.invalid_input);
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
        EXPECT_FALSE(inv.invalid_input);
        if (inv.singular) ++r.singular_steps;
        rates = run.shaped ? model::WheelRates(
                                 shaper.Step(inv.wheel_rates_radps, inv.singular, inv.b_min_abs, true, kDt))
                           : inv.wheel_rates_radps;
      }
    }
    if (degraded_uncertain) ++r.degraded_uncertain_samples;
    EXPECT_EQ(sim.Step(rates, period_s / substeps), sim::StepStatus::kOk);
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
    static std::array<Eigen::Vector3d, 3> trace_p_prev{};
    static double trace_a2_prev = 0.0;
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

void ExpectAccurate(const LoopRun& run, const LoopResult& r) {
  SCOPED_TRACE(Describe(run, r));
  std::printf("%s\n", Describe(run, r).c_str());
  EXPECT_GT(r.gamma_samples, 500);
  EXPECT_LE(r.rms_alpha_deg, 0.5);
  EXPECT_LE(r.rms_beta_deg, 0.5);
  EXPECT_LE(r.rms_gamma_deg, 2.0);
}

TEST(estimator_ClosedLoop, FlatStraightFromRestFollowsTheCommand) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    LoopRun run;
    run.seed = seed;
    run.duration_s = 10.0;
    const LoopResult r = DriveClosedLoop(run);
    ExpectAccurate(run, r);
    // Forward progress of the body within 5% of the commanded distance (10 s at 0.3 m/s
    // after the 0.375 s ramp: 2.94 m); a gamma error of 10 deg costs ~1.5% already.
    EXPECT_NEAR(r.travelled_m, r.commanded_m, 0.05 * r.commanded_m);
    EXPECT_NEAR(r.final_course_x_m, r.commanded_m, 0.05 * r.commanded_m);
  }
}

TEST(estimator_ClosedLoop, FlatTurnFromRestFollowsTheCommand) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    LoopRun run;
    run.seed = seed;
    run.duration_s = 10.0;
    run.wz_radps = 0.2;
    // Set for the gravity-only IMU; beta with the BMI088 model here: docs/BENCHMARKS.md
    // "Estimator closed loop".
    run.legacy_imu = true;
    const LoopResult r = DriveClosedLoop(run);
    ExpectAccurate(run, r);
    EXPECT_NEAR(r.travelled_m, r.commanded_m, 0.05 * r.commanded_m);
  }
}

// The rover climbs with its own estimate: the vehicle's control law (forward laid onto
// the central pod's ground, then the inverse model on the estimate) and observer
// settings (config/vehicle.toml [estimator]: common sigma 0.1 m/s, level anchor 1.5 s
// on the end pods) from rest over the ramp, the step and the stairs, seeds 1..20. The
// contact-path elevations are kept within +-100 deg (estimator.cpp) so that a riser
// cannot turn gamma by half a turn and stall the rover there. Progress is asserted as a
// count with margin: the closed loop is chaotic (a tiny change of the observer's solver
// tolerance can turn step runs from climbing to stalling; docs/BENCHMARKS.md "The
// odometric observer").
TEST(estimator_ClosedLoop, ClimbsRamp15StepAndStairsFromRest) {
  for (const char* course : {"ramp15", "step40", "stairs"}) {
    int reached = 0;
    for (std::uint32_t seed = 1; seed <= 20; ++seed) {
      LoopRun run;
      run.course = course;
      run.seed = seed;
      run.x_end_m = 5.5;      // same course section as estimator_test.cpp
      run.duration_s = 30.0;  // 4.5 m at 0.3 m/s is 15 s
      const LoopResult r = DriveClosedLoop(run);
      std::printf("%s\n", Describe(run, r).c_str());
      if (r.reached_end) ++reached;
      // The 0.5 deg target, with a margin for a stairs seed that loses the common
      // rotation (docs/ESTIMATOR.md).
      EXPECT_LE(r.rms_beta_deg, 0.6) << Describe(run, r);
    }
    std::printf("%s: reached the end in %d of 20 seeds\n", course, reached);
    // With the margin above; the counts: docs/BENCHMARKS.md "Estimator closed loop".
    EXPECT_GE(reached, 18) << course;
  }
}

// The start delayed by 0 .. 0.30 s in 10 ms steps (the phase of the riser contacts
// against the sensor and control periods, as a live run's start gives it): when the
// central pod meets the riser the body pitches at once while the front pod rolls on at
// the top, and the pod IMU's accelerometer reads an impact (> 1.5 g). Its gyro sample
// counts all the same (docs/ESTIMATOR.md): dropped with the accelerometer's, the front
// axle's velocity would miss the pod's rotation for that sample and its gamma would be
// far off for one cycle at some start phases. The central pod is not asserted: its
// first sample after landing from a hop (contact again, the estimate still on the
// falling path) is far off, one sample a landing. The worst errors of the sweep:
// docs/BENCHMARKS.md "Estimator closed loop".
// A run from rest to x = 5.5 m with the start delayed by `phase` x 10 ms.
LoopRun StartPhaseRun(const char* course, std::uint32_t seed, int phase) {
  LoopRun run;
  run.course = course;
  run.seed = seed;
  run.x_end_m = 5.5;
  run.duration_s = 30.0;
  run.rest_s = 0.01 * phase;
  return run;
}

TEST(estimator_ClosedLoop, EndPodsHoldWhenTheCentralPodMeetsTheRiserAtAnyStartPhase) {
  double worst_front_deg = 0.0;
  double worst_rear_deg = 0.0;
  for (int i = 0; i <= 30; ++i) {
    const LoopRun run = StartPhaseRun("step40", 3, i);
    const LoopResult r = DriveClosedLoop(run);
    EXPECT_TRUE(r.reached_end) << "start delayed " << run.rest_s << " s";
    EXPECT_LE(r.max_gamma_pod_deg[1], 20.0) << "front, start delayed " << run.rest_s << " s";
    EXPECT_LE(r.max_gamma_pod_deg[2], 20.0) << "rear, start delayed " << run.rest_s << " s";
    worst_front_deg = std::max(worst_front_deg, r.max_gamma_pod_deg[1]);
    worst_rear_deg = std::max(worst_rear_deg, r.max_gamma_pod_deg[2]);
  }
  std::printf("worst in-contact gamma error over 31 start phases: front %.2f deg, rear %.2f deg\n",
              worst_front_deg, worst_rear_deg);
}

// On the ramp the closed loop holds gamma near its open-loop accuracy; with a
// body-frame forward velocity the rates disagree with the mechanism (a level body on a
// slope), every wheel slips alike and persistently, and gamma drifts far (the inertial
// velocity too: slip that every pod shares for seconds is inside its slip gate and
// pulls the fused velocity along). The terrain-trace anchor closes that on uniform
// ground: the following pods' axles are held on the traced slope whatever every wheel
// slips. The figures: docs/BENCHMARKS.md "Alternatives measured against the defaults".
TEST(estimator_ClosedLoop, RampGammaAlongTheGroundVersusBodyFrameForward) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    LoopRun run;
    run.course = "ramp15";
    run.seed = seed;
    run.x_end_m = 5.5;
    run.duration_s = 30.0;
    const LoopResult along = DriveClosedLoop(run);
    std::printf("along the ground: %s\n", Describe(run, along).c_str());
    EXPECT_TRUE(along.reached_end);
    EXPECT_LE(along.rms_alpha_deg, 0.5);
    EXPECT_LE(along.rms_beta_deg, 0.5);
    EXPECT_LE(along.rms_gamma_deg, 3.0) << Describe(run, along);
    run.along_ground = false;
    run.vehicle_cycle = false;  // the vehicle always drives along the ground
    const LoopResult body = DriveClosedLoop(run);
    std::printf("body-frame forward: %s\n", Describe(run, body).c_str());
    EXPECT_LE(body.rms_gamma_deg, 3.0) << Describe(run, body);
    run.terrain_trace = false;
    const LoopResult untraced = DriveClosedLoop(run);
    std::printf("body-frame forward, no terrain trace: %s\n", Describe(run, untraced).c_str());
    EXPECT_GT(untraced.rms_gamma_deg, 3.0 * along.rms_gamma_deg) << Describe(run, untraced);
  }
}

// With the TRUE configuration in the model (the observer only watching), the control
// law alone: along the ground the observer stays within a few degrees over the step and
// the stairs; a body-frame forward velocity makes the plant slip enough to cost it far
// more (docs/BENCHMARKS.md "Alternatives measured against the defaults"). (Open loop,
// estimator_test.cpp, drives the plant's own no-slip rates.)
TEST(estimator_ClosedLoop, ModelOnTrueConfigurationStepAndStairs) {
  for (const char* course : {"step40", "stairs"}) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      LoopRun run;
      run.course = course;
      run.seed = seed;
      run.x_end_m = 5.5;
      run.duration_s = 30.0;
      run.model_on_truth = true;
      // Set for the gravity-only IMU and the harness's own 200 Hz law; the figures,
      // also at the vehicle's 100 Hz cycle: docs/BENCHMARKS.md "Estimator open loop".
      run.legacy_imu = true;
      run.vehicle_cycle = false;
      const LoopResult r = DriveClosedLoop(run);
      std::printf("model on truth: %s\n", Describe(run, r).c_str());
      EXPECT_TRUE(r.reached_end);
      EXPECT_LE(r.rms_alpha_deg, 0.5);
      EXPECT_LE(r.rms_beta_deg, 0.5);
      EXPECT_LE(r.rms_gamma_deg, 5.0) << Describe(run, r);
    }
  }
}

}  // namespace
}  // namespace rover::estimator

namespace rover::estimator {
namespace {

// The closed-loop measurement harness: per course and seed (1-20, from rest, joint
// encoders off, the vehicle's control law and observer settings) it prints gamma RMS
// per pod, alpha/beta RMS, the recovery after each riser contact, the share of cycles
// whose commanded rates are within 0.05 rad/s or 5 % of the no-slip rates of the
// motion that happened, the largest command against twice the largest no-slip rate,
// and whether the rover reached the end; per course the share of time driven degraded on
// an uncertain estimate, the time to the end, and the calibration of the reported gamma
// sigma against the actual error (Calibration). One test per course so that ctest runs
// them in parallel.
struct CourseSummary {
  int reached = 0;
  double worst_gamma_deg = 0.0;
  double worst_alpha_beta_deg = 0.0;
  double worst_recovery_s = 0.0;
  double worst_no_slip_share = 1.0;
  double worst_rate_ratio = 0.0;
  int seeds_rate_ratio_ok = 0;  ///< seeds whose commands stayed <= twice the no-slip rates
  double worst_rate_step_radps = 0.0;
  double median_worst_pod_gamma_deg = 0.0;  ///< median over seeds of the worst pod's RMS
  double median_no_slip_share = 0.0;
  double control_period_s = kDt;
  double degraded_share = 0.0;  ///< of all samples, driven degraded on an uncertain estimate
  double worst_degraded_share = 0.0;
  double mean_time_to_end_s = 0.0;  ///< over the seeds that reached the end
  double worst_time_to_end_s = 0.0;
  Calibration calibration;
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

CourseSummary MeasureCourse(const char* course, double duration_s, LoopRun base = {}) {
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
    const LoopResult r = DriveClosedLoop(run);
    std::printf("%s\n", Measurements(run, r).c_str());
    sum.control_period_s = r.control_period_s;
    sum.calibration.Add(r.calibration);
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

// Debugging aid: XP trace of one run (not part of the suite).
TEST(estimator_ClosedLoopMeasure, DISABLED_Trace) {
  LoopRun run;
  run.course = std::getenv("TRACE_COURSE") ? std::getenv("TRACE_COURSE") : "step40";
  run.seed =
      std::getenv("TRACE_SEED") ? static_cast<std::uint32_t>(std::atoi(std::getenv("TRACE_SEED"))) : 1u;
  if (const char* e = std::getenv("TRACE_INERTIAL")) run.inertial = std::atoi(e) != 0;
  if (const char* e = std::getenv("TRACE_REST")) run.rest_s = std::atof(e);
  run.x_end_m = 5.5;
  run.duration_s = 30.0;
  run.trace_t0_s = std::getenv("TRACE_T0") ? std::atof(std::getenv("TRACE_T0")) : 0.0;
  run.trace_t1_s = std::getenv("TRACE_T1") ? std::atof(std::getenv("TRACE_T1")) : 30.0;
  const LoopResult r = DriveClosedLoop(run);
  std::printf("%s\n", Measurements(run, r).c_str());
}

// Debugging aid (not part of the suite): step40 (SWEEP_COURSE, SWEEP_SEED) from rest
// with the start delayed by 0 .. SWEEP_N x 10 ms, the worst in-contact gamma error of each.
TEST(estimator_ClosedLoopMeasure, DISABLED_StartSweep) {
  const int n = std::getenv("SWEEP_N") ? std::atoi(std::getenv("SWEEP_N")) : 50;
  const char* course = std::getenv("SWEEP_COURSE") ? std::getenv("SWEEP_COURSE") : "step40";
  const std::uint32_t seed =
      std::getenv("SWEEP_SEED") ? static_cast<std::uint32_t>(std::atoi(std::getenv("SWEEP_SEED"))) : 3u;
  for (int i = 0; i <= n; ++i) {
    const LoopRun run = StartPhaseRun(course, seed, i);
    const LoopResult r = DriveClosedLoop(run);
    std::printf("rest %.2f s: worst gamma error %.2f deg at t=%.3f s (c/f/r %.2f %.2f %.2f) | %s\n",
                run.rest_s, r.max_gamma_deg, r.max_gamma_time_s, r.max_gamma_pod_deg[0],
                r.max_gamma_pod_deg[1], r.max_gamma_pod_deg[2], Measurements(run, r).c_str());
  }
}

// Measurement aid (not part of the suite): the six courses with the degraded-on-uncertain
// mode as given in the environment (UNCERT_ENTER_DEG, UNCERT_EXIT_DEG, UNCERT_SCALE; unset:
// the vehicle's configuration), UNCERT_COURSES a comma-separated subset.
TEST(estimator_ClosedLoopMeasure, DISABLED_DegradedSweep) {
  LoopRun base;
  if (const char* e = std::getenv("UNCERT_ENTER_DEG")) base.uncertain_enter_deg = std::atof(e);
  if (const char* e = std::getenv("UNCERT_EXIT_DEG")) base.uncertain_exit_deg = std::atof(e);
  if (const char* e = std::getenv("UNCERT_SCALE")) base.uncertain_scale = std::atof(e);
  const std::string courses =
      std::getenv("UNCERT_COURSES") ? std::getenv("UNCERT_COURSES") : "step40,stairs,ramp15,flat,side,rough";
  for (const char* c : {"step40", "stairs", "ramp15", "flat", "side", "rough"}) {
    if (courses.find(c) == std::string::npos) continue;
    const bool long_course =
        std::string(c) == "step40" || std::string(c) == "stairs" || std::string(c) == "ramp15";
    MeasureCourse(c, long_course ? 30.0 : 10.0, base);
  }
}

// What every course asserts: the wheel acceleration limit holds on every command
// (12 rad/s^2 x the control period) and the joints stay within the 0.5 deg target.
void ExpectCommon(const CourseSummary& s) {
  EXPECT_LE(s.worst_rate_step_radps,
            VehicleSettings().wheel_shaper.wheel_accel_limit_radps2 * s.control_period_s + 1e-9);
  EXPECT_LE(s.worst_alpha_beta_deg, 0.5);
}

// The closed-loop targets (docs/ESTIMATOR.md "Inertial velocity", "The
// terrain trace"), seeds 1-20 each, on the vehicle's own control step (VehicleCycle at
// its 100 Hz loop rate, config/vehicle.toml), all asserted: gamma <= 3 deg on step40 and
// stairs, <= 2 deg on ramp15, flat, side, rough, recovery <= 0.3 s, commands <= twice the
// no-slip rates, the acceleration limit (0.12 rad/s per 10 ms cycle), alpha/beta
// <= 0.5 deg, 20 of 20 at the end, and >= 95 % no-slip cycles on step40 and stairs. The
// degraded mode on an uncertain estimate is on (config/vehicle.toml 12 / 8 deg). What
// each course measured: docs/BENCHMARKS.md "Estimator closed loop".
TEST(estimator_ClosedLoopMeasure, Step40) {
  const CourseSummary s = MeasureCourse("step40", 30.0);
  ExpectCommon(s);
  EXPECT_EQ(s.reached, 20);
  EXPECT_EQ(s.seeds_rate_ratio_ok, 20);
  EXPECT_LE(s.worst_gamma_deg, 3.0);
  EXPECT_LE(s.worst_recovery_s, 0.3);
  EXPECT_GE(s.worst_no_slip_share, 0.95);
  // Calibration: a gamma error above 3 deg is rare (the pods on traced ground take the
  // trace's direction), where it happens (a pod on a riser) the sigma covers it, and
  // elsewhere the sigma raises no chronic alarm (figures: docs/BENCHMARKS.md "Gamma
  // uncertainty calibration").
  const Calibration& c = s.calibration;
  ASSERT_EQ(kSigmaThresholdsDeg[3], 5.0);
  EXPECT_LE(c.large, 0.01 * (c.large + c.small));
  EXPECT_GE(c.large_within_2sigma, 0.9 * c.large);
  EXPECT_LE(c.small_above[3], 0.2 * c.small);
}
TEST(estimator_ClosedLoopMeasure, Stairs) {
  const CourseSummary s = MeasureCourse("stairs", 30.0);
  ExpectCommon(s);
  EXPECT_EQ(s.reached, 20);
  EXPECT_EQ(s.seeds_rate_ratio_ok, 20);
  EXPECT_LE(s.worst_gamma_deg, 3.0);
  EXPECT_LE(s.worst_recovery_s, 0.3);
  EXPECT_GE(s.worst_no_slip_share, 0.95);
}
TEST(estimator_ClosedLoopMeasure, Ramp15) {
  const CourseSummary s = MeasureCourse("ramp15", 30.0);
  ExpectCommon(s);
  EXPECT_EQ(s.reached, 20);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
  EXPECT_GE(s.worst_no_slip_share, 0.95);
}
TEST(estimator_ClosedLoopMeasure, Flat) {
  const CourseSummary s = MeasureCourse("flat", 10.0);
  ExpectCommon(s);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
  // No false alarm on flat ground, the start from rest included: sigma > 6 deg on at
  // most 1 % of the samples (docs/BENCHMARKS.md "Gamma uncertainty calibration").
  ASSERT_EQ(kSigmaThresholdsDeg[4], 6.0);
  EXPECT_LE(s.calibration.small_above[4] + s.calibration.large_above[4],
            0.01 * (s.calibration.small + s.calibration.large));
}
TEST(estimator_ClosedLoopMeasure, Side) {
  const CourseSummary s = MeasureCourse("side", 10.0);
  ExpectCommon(s);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
}
TEST(estimator_ClosedLoopMeasure, Rough) {
  const CourseSummary s = MeasureCourse("rough", 10.0);
  ExpectCommon(s);
  EXPECT_LE(s.worst_gamma_deg, 2.0);
}

}  // namespace
}  // namespace rover::estimator
