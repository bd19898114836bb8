#pragma once
// The simulator's IMU error model (docs/SENSORS.md): what one strap-down IMU adds to
// the angular velocity and specific force of the point it sits on. Two kinds of error:
//  * the unit's own, fixed for its life and drawn from SimOptions::imu_unit_seed: the
//    zero-rate and zero-g offsets a calibration file records, scale factors, cross-axis
//    coupling, and the board's misalignment in its mounting;
//  * each run's, drawn from SimOptions::seed: the turn-on offset that changes at every
//    power-up (what the vehicle's at-rest start-up calibration takes out), the bias
//    random walk, white noise.
// Plus what the rover does to it: wheel-induced vibration and a sampling-time offset
// between the IMUs. Pure, no allocation per sample, deterministic for its seeds.
#include <Eigen/Core>

#include <random>

#include "rover/hw/imu_mounting.hpp"

namespace rover::sim {

/// Error figures of one IMU type, one standard deviation per axis; white noise as a
/// density (per-sample sigma = density / sqrt(dt)). The default is a Bosch BMI088 as it
/// comes out of the box (Datasheet()); Calibrated() is the kinder model of a unit whose
/// offsets, scale factors and alignment a calibration has already removed.
struct ImuNoise {
  double gyro_noise_density_radps_rthz = 2.44e-4;  ///< 0.014 deg/s/sqrt(Hz)
  double gyro_unit_bias_sigma_radps = 0.0175;      ///< zero-rate offset, +-1 deg/s
  double gyro_bias_sigma_radps = 1.0e-3;           ///< turn-on to turn-on change
  double gyro_bias_walk_radps_rts = 3.5e-5;
  double gyro_scale_sigma = 0.01;                  ///< sensitivity tolerance, 1 %
  double gyro_cross_axis_sigma = 0.01;             ///< cross-axis sensitivity, 1 %
  double accel_noise_density_mps2_rthz = 1.72e-3;  ///< 175 ug/sqrt(Hz)
  double accel_unit_bias_sigma_mps2 = 0.196;       ///< zero-g offset, +-20 mg
  double accel_bias_sigma_mps2 = 0.02;             ///< turn-on to turn-on change, 2 mg
  double accel_bias_walk_mps2_rts = 2.6e-4;
  double accel_scale_sigma = 0.005;       ///< sensitivity tolerance, 0.5 %
  double accel_cross_axis_sigma = 0.005;  ///< cross-axis sensitivity, 0.5 %
  /// The board's angular misalignment in its mounting (solder, screws, frame tolerance).
  double board_misalignment_sigma_rad = 0.0087;  ///< 0.5 deg
  /// Wheel-induced vibration: amplitude of the accelerometers' (z, and half of it in x)
  /// and gyros' (x, y) oscillation per rad/s of the pod's mean wheel rate, at
  /// `vibration_cycles_per_rev` cycles per wheel revolution (tread lugs, gear mesh).
  double vibration_mps2_per_radps = 0.15;
  double vibration_radps_per_radps = 0.01;
  double vibration_cycles_per_rev = 48.0;
  /// false: the accelerometers see gravity only (a quasi-static model).
  bool motion_acceleration = true;

  /// A BMI088 out of the box (the default).
  static ImuNoise Datasheet() { return {}; }
  /// Offsets, scale factors and alignment calibrated out: residual offsets only, no
  /// vibration.
  static ImuNoise Calibrated();
};

/// The ideal inputs of one sample: the frame F's angular velocity and the specific force
/// at the IMU's point, both in F; and the pod's mean wheel angle and rate for the
/// vibration.
struct ImuTruth {
  Eigen::Vector3d w_F_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_F_mps2 = Eigen::Vector3d::Zero();
  double wheel_angle_rad = 0.0;
  double wheel_rate_radps = 0.0;
};

class ImuModel {
 public:
  ImuModel() = default;
  /// Draws the unit's fixed errors from `unit_rng` and its turn-on offsets from
  /// `run_rng` (nothing when `noisy` is false: an exact IMU at its mounting).
  ImuModel(const ImuNoise& noise, const hw::ImuMounting& mounting, double time_offset_s, bool noisy,
           std::mt19937& unit_rng, std::mt19937& run_rng);

  /// One sample in the IMU's axes after dt_s (> 0, or 0 for the first sample). Draws
  /// from `run_rng` through `n01` (the caller's, so that the sequence is one stream) in a
  /// fixed order whatever the errors are, apart from the random walk, drawn only when it
  /// is on.
  void Measure(const ImuTruth& truth, double dt_s, std::mt19937& run_rng,
               std::normal_distribution<double>& n01, Eigen::Vector3d* gyro_I_radps,
               Eigen::Vector3d* accel_I_mps2);

  /// The run's total offsets in the IMU's axes (for tests and the calibration oracle).
  [[nodiscard]] Eigen::Vector3d GyroBias() const { return gyro_unit_bias_ + gyro_bias_; }
  [[nodiscard]] Eigen::Vector3d AccelBias() const { return accel_unit_bias_ + accel_bias_; }
  /// R_FI of the IMU as built: its mounting times the board's misalignment.
  [[nodiscard]] const Eigen::Matrix3d& R_FI() const { return R_FI_; }

 private:
  ImuNoise noise_;
  bool noisy_ = false;
  double time_offset_s_ = 0.0;
  Eigen::Matrix3d R_FI_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d gyro_gain_ = Eigen::Matrix3d::Identity();  ///< scale and cross-axis
  Eigen::Matrix3d accel_gain_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d gyro_unit_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_unit_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  // The previous ideal inputs (in I), for the sampling-time offset.
  bool have_prev_ = false;
  Eigen::Vector3d w_prev_I_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_prev_I_ = Eigen::Vector3d::Zero();
};

}  // namespace rover::sim
