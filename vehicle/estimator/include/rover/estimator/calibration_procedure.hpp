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
//
// With the drive, the rover then drives straight forward and back a little on the same
// floor. Its attitude does not change, so each accelerometer's reading changes only by
// the acceleration, along its frame's x: what the IMU reads across x, in proportion, is
// the turn of its axes about its frame's z (its yaw alignment), which no reading at rest
// shows and which, on a slope or a tilted rover, reads part of the tilt as one about the
// other axis.
#include <Eigen/Core>

#include <array>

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
  /// Drive straight forward and back after the averages (the rover moves).
  bool drive = false;
  double drive_speed_mps = 0.3;
  double drive_accel_mps2 = 1.0;
  double drive_leg_s = 1.5;  ///< each leg's commanded time, then as long at rest [s]
  int drive_legs = 4;        ///< forward, back, forward, back
  /// The drive fails when the accelerations along x it saw are below this (RMS about
  /// their mean): a rover that did not move [m/s^2].
  double drive_min_accel_rms_mps2 = 0.05;
  /// ... or when an IMU's yaw alignment comes out beyond this: a mounting in the config
  /// that is not the IMU's, or a rover that turned while it drove [rad].
  double drive_max_yaw_alignment_rad = 0.0873;  // 5 deg
  double gravity_mps2 = 9.8;

  /// How long the turn may take before it fails [s].
  [[nodiscard]] double TurnLimitS() const {
    return turn_time_factor * turn_rad / std::abs(turn_rate_radps) + 5.0;
  }
  /// How long the drive takes [s].
  [[nodiscard]] double DriveS() const { return 2.0 * drive_leg_s * drive_legs; }
  /// How far each leg goes [m].
  [[nodiscard]] double DriveLegM() const {
    return drive_speed_mps * std::max(0.0, drive_leg_s - drive_speed_mps / drive_accel_mps2);
  }
};

/// What the procedure commands until the next frame: a body twist on the floor's plane.
struct CalibrationMotion {
  double vx_mps = 0.0;
  double wz_radps = 0.0;
};

/// Least squares of one IMU's reading across its frame's x (its y) on the readings
/// along x and along z, all about their means. The rover's pitching as it speeds up and
/// slows down moves the reading along z with the one along x; an IMU's coupling of z
/// into y (the board's roll, its cross-axis sensitivity) would read as a yaw without z
/// in the fit.
class YawAlignmentFit {
 public:
  void Add(const Eigen::Vector3d& f_F);
  /// The turn of the IMU's axes about its frame's z that the readings show [rad].
  [[nodiscard]] double YawRad() const;
  /// The RMS about its mean of the reading along x [m/s^2].
  [[nodiscard]] double AlongRms() const;

 private:
  double n_ = 0.0;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer_ = Eigen::Matrix3d::Zero();  ///< of (x, y, z) with itself
};

class CalibrationProcedure {
 public:
  enum class Step { kFirstRest, kTurning, kSecondRest, kDriving, kDone, kFailed };

  CalibrationProcedure(CalibrationProcedureOptions options, const ImuCalibration& previous);

  /// One raw frame, aligned (ImuAligner) but not corrected. Returns the motion of B to
  /// command until the next frame: at rest but while turning or driving.
  CalibrationMotion Add(const hw::SensorFrame& frame);

  [[nodiscard]] Step step() const { return step_; }
  /// What the procedure waits for, or why it failed (static text).
  [[nodiscard]] const char* Status() const;
  /// Restarts of the averages at rest because the rover moved.
  [[nodiscard]] int restarts() const { return first_.restarts() + second_.restarts(); }
  /// The body's turn so far, from its gyro [rad].
  [[nodiscard]] double turned_rad() const { return turned_rad_; }
  /// What the file records (kDone): mountings from `previous`, gyro offsets from the last
  /// average; without the turn the horizontal accelerometer shares stay as `previous`
  /// has them, with it they come from the two readings; with the drive, the yaw
  /// alignments are `previous`'s plus what the drive showed.
  [[nodiscard]] const ImuCalibration& result() const { return result_; }

 private:
  void FinishAverages();
  CalibrationMotion Drive(const hw::SensorFrame& frame, double dt);
  void FinishDrive();

  CalibrationProcedureOptions options_;
  ImuCalibration previous_;
  ImuCalibrator first_;
  ImuCalibrator second_;
  ImuCalibration scratch_;  ///< the calibrators' running gyro offsets
  Step step_ = Step::kFirstRest;
  double turned_rad_ = 0.0;
  double turning_s_ = 0.0;
  double driving_s_ = 0.0;
  const char* failure_ = "";
  std::array<YawAlignmentFit, 3> yaw_fits_{};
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
