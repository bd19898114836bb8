#pragma once
// The IMUs as the estimator needs them (docs/SENSORS.md "Calibration"): samples in the
// frames B and Pj, at the frames' reference points, without the offsets a calibration
// knows. Two parts, both pure (no DDS, no clock: time is the frames' dt), allocation-free:
//  * ImuCalibration: what is known of each IMU (its mounting from the vehicle's config,
//    its offsets from a calibration file and from the start-up calibration) and
//    CorrectFrame, which applies it to a frame before the estimator sees it.
//  * ImuCalibrator: the at-rest calibration. It averages each gyro while the rover
//    stands still, for `startup_s` before the estimate is trusted (a power-up's gyro
//    offset is up to several deg/s: the estimator cannot run on raw gyros), restarts
//    when the rover moves, then goes on refining the gyro offsets slowly whenever the
//    rover stands (the offsets drift with temperature).
// At rest the gyro offsets are fully observable (the true rate is zero). Of the
// accelerometers' errors only the component along gravity is: the horizontal offsets are
// indistinguishable from a tilt of the IMU, so they stay as the calibration file has
// them (rover-vehicle --calibrate, docs/SENSORS.md). Where the joints' angles are known
// at rest (straight: the rover stands on one plane; or as the joint encoders read), a
// pod's tilt against the body is observable, and with it the change of the pods'
// horizontal offsets since the file against the body's (`joint_zero_max_rad`).
#include <Eigen/Core>

#include <array>

#include "rover/hw/imu_mounting.hpp"
#include "rover/hw/sensor_frame.hpp"

namespace rover::estimator {

struct ImuCalibration {
  hw::ImuMountings mounting{};  ///< [body, front, rear], as the vehicle's config has them
  /// Offsets in each IMU's own axes, subtracted from its samples [rad/s], [m/s^2].
  std::array<Eigen::Vector3d, 3> gyro_bias_I_radps{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 3> accel_bias_I_mps2{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d::Zero()};
  /// Each IMU's yaw alignment: the small turn about its frame's z between its axes as
  /// mounted and its frame's, which a level IMU cannot read (gravity is along that z)
  /// and the calibration procedure's straight drive does [rad]. Applied after the
  /// mounting.
  std::array<double, 3> yaw_alignment_rad{};

  /// The rotation from IMU k's axes into its frame: the mounting, then the yaw alignment.
  [[nodiscard]] Eigen::Matrix3d R_FI(std::size_t k) const;
};

/// The valid IMU samples of `frame` with the offsets removed, turned into their frames
/// (B, Pj), and each accelerometer moved to its frame's reference point (minus the
/// centripetal acceleration of its lever arm at the sample's rate; the angular
/// acceleration's share is left: it is second order at a rover's rates). The running
/// integrals are left raw.
void CorrectFrame(const ImuCalibration& calibration, hw::SensorFrame* frame);

/// The three IMU samples of each frame brought to one instant, the oldest sample's
/// (hw::ImuSample::sample_age_s): IMUs read on their own clocks sample a few ms apart,
/// and over a riser the pods' accelerations change within one frame, so samples a
/// fraction of a frame apart disagree on what the mechanism did. Each younger sample is
/// interpolated back toward the same IMU's previous sample (linear: a sample is its
/// period's mean); the estimator then lags by the oldest age. Ages are clamped to
/// [0, dt]; an IMU without a valid previous sample, or in a frame that is not
/// continuous (hw::SensorFrame::continuous), is left as it is. Raw samples in,
/// raw samples out (before CorrectFrame); the running integrals are not touched.
class ImuAligner {
 public:
  void Align(hw::SensorFrame* frame);

 private:
  struct Previous {
    bool valid = false;
    Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
  };
  std::array<Previous, 3> previous_{};
};

struct ImuCalibratorOptions {
  double startup_s = 1.0;  ///< at rest this long before the estimate is trusted [s]
  /// The rover stands while every wheel rate is below this [rad/s] and every gyro
  /// and accelerometer sample stays this close to its running mean.
  double wheel_rest_radps = 0.02;
  double gyro_rest_radps = 0.03;         ///< ~9 sigma of a BMI088's noise at 200 Hz
  double accel_rest_mps2 = 0.3;          ///< ~12 sigma
  double refine_time_constant_s = 20.0;  ///< the slow at-rest refinement after start-up
  double refine_after_rest_s = 0.5;      ///< standing this long before it refines
  /// The joints' zero at the start-up average's end (0 = off): the rover stands on one
  /// plane, so its joints are straight (or as the joint encoders read, with
  /// `joint_encoders`), and each end pod's accelerometer reads the body's gravity
  /// direction but for the change of their offsets across gravity since the calibration
  /// file. A pod tilted against the body by at most this much has that change taken out
  /// of its offset; a larger tilt is a rover not on one plane, and the offsets stay
  /// [rad].
  double joint_zero_max_rad = 0.0;
  bool joint_encoders = false;
};

/// What the joints' zero at the start-up average's end found.
struct JointZero {
  /// kNotOnOnePlane: a pod tilted beyond the limit against the body (turned by the
  /// joint encoders' angles when `by_joint_encoders`), and no offset changed.
  enum class Result { kNotYet, kZeroed, kNotOnOnePlane };
  Result result = Result::kNotYet;
  double largest_tilt_rad = 0.0;   ///< the end pods' larger tilt against the body
  bool by_joint_encoders = false;  ///< a pod's joints taken as its encoders read
};

class ImuCalibrator {
 public:
  enum class Phase { kCalibrating, kReady };

  explicit ImuCalibrator(ImuCalibratorOptions options = {});

  /// One raw frame (before CorrectFrame). Updates `calibration`'s gyro offsets when the
  /// start-up average completes, and slowly while the rover stands afterwards; with
  /// `joint_zero_max_rad`, the end pods' accelerometer offsets once, at that completion.
  Phase Add(const hw::SensorFrame& frame, ImuCalibration* calibration);

  [[nodiscard]] Phase phase() const { return phase_; }
  /// Why the vehicle may not drive yet (static text), or "" when ready.
  [[nodiscard]] const char* Reason() const;
  /// How often the start-up average was restarted because the rover moved.
  [[nodiscard]] int restarts() const { return restarts_; }
  /// Mean gyro sample of the completed start-up average, in each IMU's axes.
  [[nodiscard]] const std::array<Eigen::Vector3d, 3>& GyroMeanI() const { return gyro_rest_mean_; }
  /// Mean accelerometer sample of the completed start-up average, in each IMU's axes.
  [[nodiscard]] const std::array<Eigen::Vector3d, 3>& AtRestAccelI() const { return accel_rest_mean_; }
  [[nodiscard]] const JointZero& joint_zero() const { return joint_zero_; }

 private:
  [[nodiscard]] bool WheelsAtRest(const hw::SensorFrame& frame) const;
  [[nodiscard]] bool AtRest(const hw::SensorFrame& frame) const;
  void Restart();
  void ZeroJoints(const hw::SensorFrame& frame, ImuCalibration* calibration);

  ImuCalibratorOptions options_;
  Phase phase_ = Phase::kCalibrating;
  bool moved_ = false;  ///< the current start-up average was restarted
  int restarts_ = 0;
  double rest_s_ = 0.0;  ///< standing still this long
  int samples_ = 0;
  std::array<Eigen::Vector3d, 3> gyro_sum_{};
  std::array<Eigen::Vector3d, 3> accel_sum_{};
  std::array<Eigen::Vector3d, 3> gyro_mean_{};  ///< running means for the rest test
  std::array<Eigen::Vector3d, 3> accel_mean_{};
  std::array<Eigen::Vector3d, 3> gyro_rest_mean_{};
  std::array<Eigen::Vector3d, 3> accel_rest_mean_{};
  JointZero joint_zero_;
};

/// What a calibration file records after a completed at-rest average (`done` ready):
/// the gyro offsets it found and, of each accelerometer's offset, the share along
/// gravity (its mean reading's magnitude against `gravity_mps2`); the horizontal shares
/// are not observable at rest and stay as `previous` has them. Mountings from `previous`.
[[nodiscard]] ImuCalibration AtRestFileCalibration(const ImuCalibrator& done, const ImuCalibration& previous,
                                                   double gravity_mps2);

}  // namespace rover::estimator
