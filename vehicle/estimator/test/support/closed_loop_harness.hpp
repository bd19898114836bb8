#pragma once
// The estimator in closed loop in one process, as the real vehicle runs it: every
// control cycle the vehicle's own control step (rover::vehicle::VehicleCycle: the
// controller with its limits and degraded modes, the inverse model on the ESTIMATED
// configuration, the wheel shaping) with the vehicle's settings computes the wheel
// rates, so an estimate error shows up in the wheel rates, the plant slips or deforms,
// and that motion feeds back into the estimator. Starts from rest, joint encoders
// disabled, sensor noise on; scored against the simulator's truth. The one harness of
// estimator_closed_loop_test and the estimator_sweep tool.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "rover/common/units.hpp"
#include "rover/estimator/estimator.hpp"
#include "rover/vehicle/config.hpp"

namespace rover::sim {
struct GroundTruth;
}  // namespace rover::sim
namespace rover::vehicle {
class VehicleCycle;
}  // namespace rover::vehicle

namespace rover::estimator::closed_loop {

constexpr double kDeg = rover::kDegToRad;
constexpr double kDt = 0.005;  // the sensor rate (200 Hz)

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

struct LoopRun {
  const char* course = "flat";
  std::uint32_t seed = 1;
  double vx_mps = 0.3;
  double wz_radps = 0.0;
  double duration_s = 1e9;  ///< stop after this time ...
  double x_end_m = 1e9;     ///< ... or when O passes this course position
  /// The simulator's IMU model, "datasheet" or "calibrated" (docs/SENSORS.md); nullptr:
  /// the vehicle's settings' (sim.imu). The kinder model by default: every seed runs
  /// other IMU units (imu_unit_seed), so the settings' calibration file is not theirs;
  /// datasheet runs make their own (calibration_file).
  const char* sim_imu = "calibrated";
  /// How long before each frame's stamp the simulator's IMUs [body, front, rear] sample
  /// [s] (NaN: the IMU model's own; docs/SENSORS.md "Mounting and timing").
  std::array<double, 3> sim_imu_time_offset_s{kUnset, kUnset, kUnset};
  /// Every length of the simulator's mechanism times this: a plant that is not quite
  /// what the vehicle's config says (the vehicle keeps its own geometry).
  double sim_geometry_scale = 1.0;
  /// The vehicle's start-up IMU calibration [s] (NaN: the settings').
  double startup_calibration_s = kUnset;
  /// The start-up calibration's zero of the joints as the settings have it
  /// (ImuConfig::startup_joint_zero_max_rad); false: off.
  bool joint_zero = true;
  /// Before the run, the calibration procedure with the turn and the drive
  /// (rover-vehicle --calibrate --calibrate-turn --calibrate-drive) on the same IMU units
  /// on flat ground, in another power-up (its own turn-on offsets); the run loads the
  /// file it writes.
  bool calibration_file = false;
  /// false: that procedure without the drive (no yaw alignments in the file).
  bool calibration_drive = true;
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
  /// false: a path direction is never held as ill-conditioned
  /// (EstimatorOptions::gamma_ill_conditioned_enter_share = 0).
  bool hold_ill_conditioned_direction = true;
  /// Print a time series (t, truth and estimate) between these times.
  double trace_t0_s = 1e9;
  double trace_t1_s = -1.0;
  /// Stand still (zero command) for this long before driving.
  double rest_s = 0.0;
  /// Called after every vehicle cycle (vehicle_cycle only) with the truth after the
  /// plant's steps and the vehicle's cycle (its output with the estimate they fed, its
  /// controller): what a consumer of the vehicle's estimate (the operator assistance)
  /// sees and may act on, scored on the truth.
  std::function<void(const sim::GroundTruth&, vehicle::VehicleCycle&)> on_cycle;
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
  /// Per pod, over the same samples: the largest angle between the truth's path tangent
  /// at a frame's end and the axle's displacement over the frame. Sensors integrated over
  /// a frame can only tell that displacement: where the path turns at a kink (the foot
  /// of a ramp), the truth has turned before any motion along the new tangent exists.
  std::array<double, 3> max_frame_turn_pod_deg{};
  /// Per pod, over the same samples: the largest error against the nearer of the truth
  /// and the contact angle of a pod moving along the frame's displacement (what an
  /// estimate from frame-integrated sensors could at best have said).
  std::array<double, 3> max_gamma_frame_limited_pod_deg{};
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
  int invalid_inputs = 0;      ///< cycles whose inverse model rejected its input
  int failed_steps = 0;        ///< simulator steps that did not return kOk
  long inertial_restarts = 0;  ///< EstimatorOutput::inertial_restarts at the end
  JointZero joint_zero;        ///< what the start-up calibration's zero of the joints found
};

/// The vehicle's settings as shipped: config/vehicle.toml under `source_dir` over the
/// defaults, loaded once (a test cannot run without them: a bad file aborts, naming it).
const vehicle::VehicleConfig& ShippedVehicleSettings(const std::string& source_dir);

/// One run with the vehicle's settings `settings` (config/vehicle.toml over the
/// defaults). Scores like estimator_test.cpp's Drive(): gamma while the pod is in
/// contact, except within 0.1 s after its true value jumped by more than 20 deg in one
/// step (a wheel meeting a riser touches two faces at once: gamma is set-valued there).
/// Prints one line per sample between run.trace_t0_s and run.trace_t1_s.
LoopResult DriveClosedLoop(const vehicle::VehicleConfig& settings, const LoopRun& run);

/// One line: the run, its duration, alpha/beta/gamma RMS, progress, singular steps.
std::string Describe(const LoopRun& run, const LoopResult& r);
/// One line: what MeasureCourse prints per seed.
std::string Measurements(const LoopRun& run, const LoopResult& r);

/// A run from rest to x = 5.5 m (4.5 m at 0.3 m/s is 15 s; at most 30 s): the course
/// section the closed-loop tests score.
LoopRun CourseSectionRun(const char* course, std::uint32_t seed);
/// CourseSectionRun with the start delayed by `phase` x 10 ms.
LoopRun StartPhaseRun(const char* course, std::uint32_t seed, int phase);

// The closed-loop measurement harness: per course and seed (1-20, from rest, joint
// encoders off, the vehicle's control law and observer settings) it prints gamma RMS
// per pod, alpha/beta RMS, the recovery after each riser contact, the share of cycles
// whose commanded rates are within 0.05 rad/s or 5 % of the no-slip rates of the
// motion that happened, the largest command against twice the largest no-slip rate,
// and whether the rover reached the end; per course the share of time driven degraded on
// an uncertain estimate, the time to the end, and the calibration of the reported gamma
// sigma against the actual error (Calibration). Runs the seeds one after another and
// prints what it measured, per seed and per course.
struct CourseSummary {
  int reached = 0;
  double worst_gamma_deg = 0.0;  ///< the worst pod's gamma RMS, worst seed
  /// Per pod [central, front, rear], worst seed: the largest in-contact gamma error (the
  /// samples LoopResult scores), and the fewest in-contact samples a pod had.
  std::array<double, 3> worst_sample_pod_deg{};
  std::array<double, 3> worst_frame_turn_pod_deg{};     ///< LoopResult::max_frame_turn_pod_deg
  std::array<double, 3> worst_frame_limited_pod_deg{};  ///< LoopResult::max_gamma_frame_limited_pod_deg
  int fewest_pod_samples = std::numeric_limits<int>::max();
  double worst_progress = 1e9;  ///< course distance over commanded distance, worst seed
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
  int invalid_inputs = 0;  ///< over the seeds (LoopResult)
  int failed_steps = 0;
  long inertial_restarts = 0;
  /// The pods' tilt against the body at the joints' zero, median and worst seed [deg],
  /// and the seeds it refused (JointZero::Result::kNotOnOnePlane).
  double median_joint_zero_tilt_deg = 0.0;
  double worst_joint_zero_tilt_deg = 0.0;
  int joint_zero_refused = 0;
};

/// Seeds 1-20 of `course` from `base` (to x = 5.5 m, or base.x_end_m if it sets one, or
/// `duration_s`), printed per seed and summed up.
CourseSummary MeasureCourse(const vehicle::VehicleConfig& settings, const char* course, double duration_s,
                            LoopRun base = {});

}  // namespace rover::estimator::closed_loop
