#pragma once
// The vehicle's IMUs in its configuration (docs/SENSORS.md "Calibration"): their
// mountings ([imu.body], [imu.front], [imu.rear] in config/vehicle.toml), the start-up
// calibration's duration, and the calibration file that rover-vehicle --calibrate writes
// and the vehicle loads (the offsets that cannot be found at every start). Pure: files
// only, no DDS.
#include <toml++/toml.h>

#include <string>

#include "rover/common/status.hpp"
#include "rover/common/units.hpp"
#include "rover/estimator/imu_calibration.hpp"

namespace rover::vehicle {

/// The IMUs' names in the config and the calibration file, [body, front, rear].
inline constexpr const char* kImuNames[3] = {"body", "front", "rear"};

struct ImuConfig {
  /// Mountings from the config; offsets from the calibration file (zero without one).
  estimator::ImuCalibration calibration;
  /// "" = none; relative in a config file: beside that file.
  std::string calibration_file;
  double startup_calibration_s = 1.0;  ///< at rest this long before driving [s]; 0 = off
  /// At the start-up calibration's end, the end pods' accelerometers are aligned with
  /// the body's when tilted against it by at most this much: the rover starts on one
  /// plane (estimator::ImuCalibratorOptions::joint_zero_max_rad) [rad]; 0 = off, and off
  /// with the start-up calibration.
  double startup_joint_zero_max_rad = 1.5 * kDegToRad;
  /// The wheels' vibration cycles per revolution, cancelled from the IMU samples
  /// (estimator::VibrationCanceller); 0 = off.
  double vibration_cycles_per_rev = 48.0;
};

/// The [imu] table of vehicle.toml (kInvalidArgument naming the key on a bad value).
[[nodiscard]] Status LoadImuTable(const toml::table& imu, ImuConfig* config);

/// Reads a calibration file's offsets into `calibration` (its mountings untouched):
/// kNotFound / kParseError / kInvalidArgument naming the file and the key.
[[nodiscard]] Status LoadImuCalibrationFile(const std::string& path, estimator::ImuCalibration* calibration);

/// Writes `calibration`'s offsets as a calibration file, `header` as its leading
/// comment lines, atomically (rover/common/file.hpp: kIoError naming the file).
[[nodiscard]] Status WriteImuCalibrationFile(const std::string& path,
                                             const estimator::ImuCalibration& calibration,
                                             const std::string& header);

}  // namespace rover::vehicle
