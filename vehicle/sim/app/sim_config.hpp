#pragma once
// rover-sim's configuration: a TOML file (config/sim.toml documents every key and its
// default) that command-line flags override. Pure: no DDS.
#include <cstdint>
#include <limits>
#include <string>

#include "rover/common/status.hpp"
#include "rover/model/geometry.hpp"
#include "rover/sim/drivetrain.hpp"
#include "rover/sim/frame_faults.hpp"
#include "rover/sim/terrain.hpp"

namespace rover::sim_app {

struct SimAppConfig {
  std::string vehicle_id = "rover1";  ///< the only vehicle whose setpoints it takes; key of its topics
  std::string log_level = "info";
  double duration_s = 0.0;  ///< stop after this long [s]; 0 = until SIGINT/SIGTERM
  double rate_hz = 200.0;   ///< simulator steps = sensor frames [Hz]
  /// No setpoint (or a disabled one) for this long: brake to zero (the drivers' own
  /// watchdog, independent of the vehicle's).
  double setpoint_timeout_s = 0.2;
  std::string course = "flat";  ///< built-in course name or terrain file
  uint32_t seed = 1;            ///< the simulator's noise and the faults' draws
  double start_x_m = std::numeric_limits<double>::quiet_NaN();  ///< NaN = the course's start
  bool sensor_noise = true;
  /// "datasheet": IMUs out of the box (docs/SENSORS.md); "calibrated": offsets, scale
  /// factors and alignment calibrated out (the kinder model).
  std::string imu = "datasheet";
  uint32_t imu_unit_seed = 1;  ///< which IMU units are fitted (their fixed errors)
  bool joint_encoders = true;
  model::Geometry geometry;
  sim::DrivetrainOptions drivetrain;  ///< rate_limit_radps follows geometry.wheel_rate_limit_radps
  sim::FrameFaultOptions faults;      ///< seed follows `seed`
  std::string invalid_imu = "none";   ///< none, body, front, rear (-> faults.invalid_imu)
};

/// Reads a config file over *out (only on success; unknown keys are errors). Errors
/// name the file and the key.
[[nodiscard]] Status LoadSimConfigFile(const std::string& path, SimAppConfig* out);

/// Checks the values that flags may have set and derives the dependent fields
/// (faults.invalid_imu and seed, drivetrain.rate_limit_radps). kInvalidArgument naming
/// the option's config key.
[[nodiscard]] Status FinishSimConfig(SimAppConfig* config);

/// The course: a built-in name, else a terrain file (kNotFound: neither; kParseError:
/// a malformed file), the message prefixed with "terrain".
[[nodiscard]] Result<sim::TerrainCourse> LoadCourse(const std::string& course);

}  // namespace rover::sim_app
