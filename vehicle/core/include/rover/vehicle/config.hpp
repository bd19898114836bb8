#pragma once
// rover-vehicle's configuration: a TOML file (config/vehicle.toml documents every
// key and its default) that command-line flags override. Pure: no DDS.
#include <cstdint>
#include <limits>
#include <string>

#include "rover/control/controller.hpp"
#include "rover/control/wheel_shaper.hpp"
#include "rover/model/geometry.hpp"
#include "rover/vehicle/imu_config.hpp"
#include "rover/common/status.hpp"
#include "rover/common/units.hpp"

namespace rover::vehicle {

struct SimConfig {
  std::string course = "flat";  ///< built-in course name or a terrain file path
  uint32_t seed = 1;
  bool sensor_noise = true;
  /// The simulated IMUs: "datasheet" (out of the box; docs/SENSORS.md) or "calibrated"
  /// (offsets, scale factors and alignment calibrated out: the kinder model).
  std::string imu = "datasheet";
  bool joint_encoders = true;                                   ///< simulate passive-joint encoders
  double start_x_m = std::numeric_limits<double>::quiet_NaN();  ///< NaN = course start
  double rate_hz = 200.0;  ///< sensor/plant rate (substeps of the control loop)
  /// The simulated motors (rover-sim's [drivetrain] and its defaults): first-order lag
  /// of each speed loop [s] (0 = none) and the motors' own acceleration limit.
  double motor_time_constant_s = 0.005;
  double motor_accel_limit_radps2 = 20.0;
};

/// The ROS 2 standard outputs (docs/ROS2.md): frame names per REP-105.
struct RosConfig {
  bool enabled = true;
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string frame_prefix;                    ///< prepended to every robot frame and joint name
  std::string robot_name = "roverlink_rover";  ///< the URDF's robot name
};

/// Operator assistance (docs/ASSIST.md): the margin prediction and its warnings.
struct AssistConfig {
  double prediction_rate_hz = 5.0;  ///< rt/rover/prediction (0 = off)
  /// Speed assistance (docs/ASSIST.md "Speed assistance"): cap the forward speed from
  /// each prediction. Off by default; needs the prediction.
  bool speed_assist = false;
  double stop_margin_m = 0.10;  ///< it stops this far short of where it must not go
  /// Stability (force-angle measure over its flat-ground value) below these warns / is
  /// critical.
  double stability_warn = 0.5;
  double stability_critical = 0.25;
};

struct VehicleConfig {
  std::string vehicle_id = "rover1";
  double loop_rate_hz = 100.0;
  double state_rate_hz = 50.0;
  /// rt/rover/state/decimated: every Nth state, N = round(state_rate_hz / this), for
  /// operators behind a slow link (docs/DEPLOYMENT.md); 0 = not published.
  double decimated_state_rate_hz = 10.0;
  double diagnostics_rate_hz = 1.0;
  /// SCHED_FIFO priority of the loop thread (1..99; 0 = normal scheduling). Needs
  /// root or CAP_SYS_NICE; without it the vehicle warns and runs normally.
  int realtime_priority = 0;
  /// Busy-wait this long before each deadline instead of sleeping [us] (0 = off):
  /// trades that much CPU per cycle for a punctual wake-up (docs/BENCHMARKS.md).
  double spin_us = 0.0;
  /// With spin_us > 0: at the start of the spin window, rehearse the cycle on scratch
  /// copies (VehicleCycle::Rehearse) so that the deadline's compute runs on warm caches.
  bool warm_caches = true;
  /// Pin the loop thread to this CPU (-1 = no pinning); with real-time scheduling, a
  /// CPU that the busy interrupts do not go to (docs/CONTROL.md).
  int loop_cpu = -1;
  control::ControllerConfig control;  ///< vehicle_id is kept equal to the one above
  model::Geometry geometry;
  std::string plant = "sim";  ///< a plant by name: "sim" (simulator module) or "dds" (drivers)
  SimConfig sim;
  ImuConfig imu;  ///< mountings, start-up calibration, calibration file
  bool estimator_use_joint_encoders = true;
  /// Contact-angle observer settings (rover::estimator::EstimatorOptions). The
  /// vehicle runs it in closed loop (its wheel rates come from the estimate), where
  /// the observer's unanchored common rotation feeds back through the model; these
  /// defaults anchor it (docs/BENCHMARKS.md and the estimator header give the
  /// trade-off against open-loop accuracy on steps).
  double estimator_gamma_common_sigma_mps = 0.1;
  double estimator_gamma_level_time_constant_s = 1.5;
  /// Wheel commands (docs/CONTROL.md "Wheel commands"): per-wheel acceleration limit,
  /// singular-flag exit threshold, and the damping of the inverse model's B^-1.
  control::WheelShaperOptions wheel_shaper;
  double inverse_b_damping = 0.1;
  /// Degraded mode on an uncertain configuration estimate: entered when the largest
  /// gamma 1-sigma exceeds `enter`, left below `exit` [rad]; enter = 0 turns it off.
  /// The limits then scale by control.uncertain_limit_scale. 12 / 8 deg: the estimate's
  /// sigma is above 12 deg only where the stairs' risers leave it uncertain, on none of
  /// the other courses, so the mode slows the rover only where the estimate is poor
  /// (docs/CONTROL.md "Degraded mode on an uncertain estimate").
  double estimate_uncertain_enter_rad = DegToRad(12.0);
  double estimate_uncertain_exit_rad = DegToRad(8.0);
  /// DDS plant: no accepted sensor frame for this long -> stop (fail safe).
  double sensor_timeout_s = 0.1;
  /// DDS plant: the drivers' frame rate [Hz] (docs/DRIVERS.md); the frame gate's
  /// nominal period for frames whose stamps cannot be trusted.
  double frame_rate_hz = 200.0;
  double climb_step_height_m = 0.40;  ///< step height the published climb margin assumes
  double duration_s = 0.0;            ///< stop after this long (0 = until a signal)
  std::string log_level = "info";
  /// rt/cmd_vel as geometry_msgs/msg/TwistStamped (stamp checked) instead of Twist.
  bool cmd_vel_stamped = false;
  /// Accepted commands reach the (DDS) plant at once instead of at the next cycle.
  bool event_driven = true;
  RosConfig ros;
  AssistConfig assist;
};

/// Loads a TOML file over the defaults in *config (unchanged on an error). The error
/// names the file and, for syntax errors, line:col (kParseError), or the key's dotted
/// name for bad values or unknown keys (kInvalidArgument).
[[nodiscard]] Status LoadVehicleConfigFile(const std::string& path, VehicleConfig* config);

/// Reads the files the config names (imu.calibration_file), after flags were applied.
[[nodiscard]] Status LoadReferencedFiles(VehicleConfig* config);

/// Checks cross-field consistency after flags were applied (rates, plant kind).
[[nodiscard]] Status ValidateVehicleConfig(const VehicleConfig& config);

}  // namespace rover::vehicle
