#pragma once
// One control cycle of the vehicle, without DDS: command handling (controller),
// configuration estimate (estimator), inverse velocity model with saturation, and
// after the plant ran the new sensor frames into the estimator. The app runs it at a
// fixed rate; what only the published state needs (forward model: measured twist and
// slip; statics and the traction ellipsoid) is ComputeMonitoring, which the app runs
// on its state thread on a copy.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/control/controller.hpp"
#include "rover/control/wheel_shaper.hpp"
#include "rover/estimator/estimator.hpp"
#include "rover/estimator/imu_calibration.hpp"
#include "rover/model/model.hpp"
#include "rover/hw/plant.hpp"
#include "rover/hw/sensor_frame.hpp"
#include "rover/vehicle/config.hpp"

namespace rover::vehicle {

using estimator::PodEstimate;  ///< alpha, beta, rates, 4x4 covariance, gamma, contact

struct ConfigurationEstimate {
  model::Configuration config;  ///< what the model uses this cycle
  PodEstimate front;
  PodEstimate rear;
  bool valid = false;  ///< false until the estimator has seen sensor data
  /// While not valid: why (static text), the detail of the mode the vehicle stands in.
  const char* not_ready_reason = "waiting for sensor data";
  /// Per pod [central, front, rear]: estimated longitudinal slip [m/s] and gamma
  /// 1-sigma [rad] (estimator::EstimatorOutput; zero from the truth source).
  std::array<double, 3> slip_mps{};
  std::array<bool, 3> slipping{};
  std::array<double, 3> gamma_sigma_rad{};
  /// The body's pitch (+ nose down) and roll [rad] from the body IMU (valid with the
  /// estimate): the attitude of the vehicle's odometry.
  double body_pitch_rad = 0.0;
  double body_roll_rad = 0.0;
  /// Velocity of O along its path (forward, up) in the level heading frame [m/s]: the
  /// estimator's fusion of the wheels and the IMUs (velocity_valid with the estimate).
  std::array<double, 2> v_O_H_mps{};
  bool velocity_valid = false;
  /// Times the estimator lost its inertial velocity and started it again from the wheels
  /// (estimator::EstimatorOutput::inertial_restarts; docs/ESTIMATOR.md).
  long inertial_restarts = 0;
  /// The body's angular rate in B [rad/s] from the newest valid body-IMU sample, with
  /// its calibration applied (offsets out, mounting undone): what the odometry's heading
  /// integrates. body_rate_valid once there is one and the calibration is done.
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero();
  bool body_rate_valid = false;
  /// What the start-up calibration's zero of the joints found (EstimatorSource;
  /// ImuConfig::startup_joint_zero_max_rad): the vehicle's log says it once.
  estimator::JointZero joint_zero;
};

/// Turns sensor frames into the configuration estimate. The vehicle uses the
/// passive-joint estimator (rover::estimator); a simulator plant offers its truth
/// (rover/sim_plant/truth_source.hpp) for tests and `--estimator truth`.
class ConfigurationSource {
 public:
  virtual ~ConfigurationSource() = default;
  virtual void Update(const hw::SensorFrame& frame) = 0;
  [[nodiscard]] virtual const ConfigurationEstimate& Estimate() const = 0;
  /// Runs an update on a scratch copy, leaving the estimate untouched: a cache warm-up
  /// (see VehicleCycle::Rehearse). Default: nothing.
  virtual void Rehearse(const hw::SensorFrame& /*frame*/) {}
};

struct CycleOutput {
  control::ControlOutput control;
  model::InverseResult inverse;  ///< wheel rates commanded (after saturation)
  model::WheelRates wheel_command_radps = model::WheelRates::Zero();
  bool wheels_enabled = false;
  model::WheelRates wheel_measured_radps = model::WheelRates::Zero();
  model::ForwardResult forward;  ///< measured twist and slip residual
  model::TractionResult traction;
  model::ClimbCheck climb;
  ConfigurationEstimate estimate;
  /// The estimate is uncertain beyond the configured threshold (the controller drives degraded).
  bool estimate_uncertain = false;
  hw::Health plant;  ///< as the loop saw it this cycle
  /// Accumulated wheel angles of the newest encoder sample and its plant time
  /// (wheel_stamp_s < 0: none yet): joint states, TF and odometry increments.
  std::array<double, model::kNumWheels> wheel_angle_rad{};
  double wheel_stamp_s = -1.0;
  /// The newest valid body-IMU angular rate, in B [rad/s] (body_gyro_valid), calibrated
  /// (ConfigurationEstimate::w_B_radps): the odometry's heading while the wheels slip.
  Eigen::Vector3d body_gyro_radps = Eigen::Vector3d::Zero();
  bool body_gyro_valid = false;
  /// The newest sensor frame the estimate has seen: its seq (0: none yet) and sample
  /// time on the plant's clock [s]. The key of the plant's truth, where it has one.
  uint64_t sensor_seq = 0;
  double sensor_stamp_s = 0.0;
};

/// What the event-driven command path computed (VehicleCycle::ApplyNow).
struct CommandApplication {
  control::ControlOutput control;
  model::InverseResult inverse;
  model::WheelRates wheel_command_radps = model::WheelRates::Zero();
  bool wheels_enabled = false;
  double dt_s = 0.0;  ///< the rate limits' time step: since the previous application
};

class VehicleCycle {
 public:
  VehicleCycle(const VehicleConfig& config, const Clock& clock,
               std::unique_ptr<ConfigurationSource> estimator);

  /// Command side: call from any thread but serialised with Compute (the app's mutex).
  control::Controller& controller() { return controller_; }

  /// Computes this period's wheel rates from the commands and the current estimate.
  /// An unhealthy `plant` forces a stop (fail safe) with its reason as the detail.
  const CycleOutput& Compute(double dt_s, const hw::Health& plant);

  /// After the plant ran: feeds the new sensor frames to the estimator and keeps the
  /// measured wheel rates. What only the published state needs is ComputeMonitoring.
  const CycleOutput& Observe(const std::vector<hw::SensorFrame>& frames);

  /// Cache warm-up, results discarded, no state changed: the inverse model on the
  /// current estimate and an estimator update of the last frame on a scratch copy. The
  /// app calls it at the start of its spin window before a deadline: the loop sleeps
  /// through most of each period while other processes evict its code and data, and
  /// refetching them makes the cycle's compute a multiple of its hot time
  /// (docs/BENCHMARKS.md "Loop timing").
  void Rehearse();

  [[nodiscard]] const CycleOutput& output() const { return out_; }
  /// The estimate is uncertain beyond `estimate_uncertain_enter_rad` (and not yet back
  /// below `estimate_uncertain_exit_rad`): the controller drives degraded.
  [[nodiscard]] bool uncertain() const { return uncertain_; }

  /// Event-driven command path (docs/CONTROL.md "The loop and its threads"): right
  /// after the controller accepted a command, one controller step over the time since
  /// the previous application (an ApplyNow or a Compute), the inverse model on the
  /// latest shared estimate, and the fail-safe gates of Compute with the plant health
  /// Compute last saw. Call with the app's command lock held, like controller(); it
  /// touches neither the estimator nor output(). The next Compute then steps the
  /// limits over the time since this application instead of a whole period.
  const CommandApplication& ApplyNow();

  /// With the command lock held, for a caller that observes after Compute (the loop
  /// observes first, and Compute shares the estimate it used): the estimate ApplyNow uses.
  void ShareEstimate() { shared_estimate_ = out_.estimate; }

 private:
  /// The inverse model on the current estimate and the limited command.
  [[nodiscard]] model::InverseResult InverseOnEstimate() const;
  [[nodiscard]] model::InverseResult InverseOn(const ConfigurationEstimate& estimate,
                                               const model::Twist& limited) const;
  /// The tail both paths share after the controller step: the inverse model on
  /// `estimate`, the fail-safe gates (e-stop, plant health, estimate valid; the mode
  /// and detail say why), the wheel shaping over `step_s` and the singular flag's
  /// hysteresis for the next controller step.
  void GateAndShape(const ConfigurationEstimate& estimate, const hw::Health& plant, double step_s,
                    control::ControlOutput* control, model::InverseResult* inverse,
                    model::WheelRates* wheel_command_radps, bool* wheels_enabled);

  VehicleConfig config_;
  const Clock& clock_;
  control::Controller controller_;
  std::unique_ptr<ConfigurationSource> estimator_;
  CycleOutput out_;
  bool last_singular_ = false;
  control::WheelShaper wheel_shaper_;  ///< acceleration limit, singular hysteresis
  bool uncertain_ = false;             ///< gamma uncertainty beyond the threshold (hysteresis)
  hw::SensorFrame last_frame_;
  bool has_frame_ = false;
  model::InverseResult rehearsal_;  ///< Rehearse()'s result, kept so it is computed
  // Shared by Compute and ApplyNow (both under the app's command lock).
  ConfigurationEstimate shared_estimate_;
  /// Unknown until the first Compute: no motion from an event before it (fail safe).
  hw::Health shared_plant_ = hw::Health::Fault("plant: not checked yet");
  int64_t last_apply_mono_ns_ = -1;
  bool applied_since_compute_ = false;
  CommandApplication application_;
};

/// What only the published state needs, on a copy of a cycle's output: the forward
/// model on the measured wheel rates (measured twist, slip residual) and the statics /
/// traction ellipsoid. The vehicle runs it on its state-publishing thread, off the
/// control loop: no control decision depends on it.
void ComputeMonitoring(const VehicleConfig& config, CycleOutput* out);

}  // namespace rover::vehicle
