#pragma once
// The calibration procedure's steps (docs/SENSORS.md "Calibration procedure"), pure: fed
// one aligned raw frame at a time, it says which yaw rate to command and, at the end,
// what the calibration file records. rover-vehicle --calibrate runs it over a plant; the
// estimator's closed-loop harness runs it over the simulator.
//
// At rest alone it finds the gyro offsets and each accelerometer's offset along gravity
// (AtRestFileCalibration). With the turn, the rover then turns on the spot by half a
// revolution and stands again: on a planar floor each frame's tilt flips in its own axes
// with the turn, while what the IMU adds to gravity does not (its offsets, and the share
// of its misalignment and cross-axis coupling that a level IMU reads as a tilt). The mean
// of the two readings, turned into the frame by the configured mounting, has no tilt
// left: its horizontal part is that error, which a start-up at rest cannot see.
#include <Eigen/Core>

#include <cmath>

#include "rover/estimator/imu_calibration.hpp"
#include "rover/hw/sensor_frame.hpp"

namespace rover::estimator {

struct CalibrationProcedureOptions {
  double rest_s = 10.0;  ///< each average at rest [s]
  bool turn = false;     ///< turn half a revolution between two averages (the rover moves)
  double turn_rate_radps = 0.3;
  /// The body gyro's turn (from the first average's offsets) at which the command
  /// stops; the motors' lag adds a little. Anything within +-30 deg of 180 deg serves.
  double turn_rad = 3.14159265358979323846;
  /// The turn fails when it has not got there after this many times its nominal time
  /// plus 5 s (wheels slipping on the spot, a blocked rover).
  double turn_time_factor = 2.0;
  double gravity_mps2 = 9.8;

  /// How long the turn may take before it fails [s].
  [[nodiscard]] double TurnLimitS() const {
    return turn_time_factor * turn_rad / std::abs(turn_rate_radps) + 5.0;
  }
};

class CalibrationProcedure {
 public:
  enum class Step { kFirstRest, kTurning, kSecondRest, kDone, kFailed };

  CalibrationProcedure(CalibrationProcedureOptions options, const ImuCalibration& previous);

  /// One raw frame, aligned (ImuAligner) but not corrected. Returns the yaw rate of B to
  /// command until the next frame [rad/s]: 0 but while turning.
  double Add(const hw::SensorFrame& frame);

  [[nodiscard]] Step step() const { return step_; }
  /// What the procedure waits for, or why it failed (static text).
  [[nodiscard]] const char* Status() const;
  /// Restarts of the averages at rest because the rover moved.
  [[nodiscard]] int restarts() const { return first_.restarts() + second_.restarts(); }
  /// The body's turn so far, from its gyro [rad].
  [[nodiscard]] double turned_rad() const { return turned_rad_; }
  /// What the file records (kDone): mountings from `previous`, gyro offsets from the last
  /// average; without the turn the horizontal accelerometer shares stay as `previous`
  /// has them, with it they come from the two readings.
  [[nodiscard]] const ImuCalibration& result() const { return result_; }

 private:
  void Finish();

  CalibrationProcedureOptions options_;
  ImuCalibration previous_;
  ImuCalibrator first_;
  ImuCalibrator second_;
  ImuCalibration scratch_;  ///< the calibrators' running gyro offsets
  Step step_ = Step::kFirstRest;
  double turned_rad_ = 0.0;
  double turning_s_ = 0.0;
  ImuCalibration result_;
};

/// The two-position accelerometer offsets: `first` and `second` completed averages at
/// rest, half a revolution apart on a planar floor. Each IMU's offset, in its own axes:
/// horizontally (in its frame, by `previous`'s mounting) the mean of the two readings;
/// along the frame's z what makes each reading's magnitude g (the mean of the two). Gyro offsets from
/// `second`, mountings from `previous`.
[[nodiscard]] ImuCalibration TwoPositionFileCalibration(const ImuCalibrator& first,
                                                        const ImuCalibrator& second,
                                                        const ImuCalibration& previous, double gravity_mps2);

}  // namespace rover::estimator
