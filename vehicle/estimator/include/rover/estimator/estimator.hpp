#pragma once
// Passive-joint and contact-angle estimator. Pure: no DDS, no clocks; one Update() per
// SensorFrame (200 Hz), no allocation after construction. It knows only the sensors
// (IMUs, wheel encoders, optional joint encoders) and the vehicle's geometry.
//  * alpha, beta per end pod: a 4-state Kalman filter each (gyro rates, accelerometer
//    tilt with the motion model of the IMUs' points, optional joint encoders, gates);
//  * gamma per pod: a contact observer that fits the axle velocities in a level
//    heading frame to the pods' rolling speeds (non-penetration across the track,
//    wheel speed along it), with priors on the common rotation and a weak level anchor;
//  * per pod: a slip estimate and the gamma uncertainty (outputs), and an optional
//    inertial velocity fused with the odometry (off by default: measured worse).
// Design, the reasons for each choice, and the measurements: docs/ESTIMATOR.md.
#include <Eigen/Core>

#include <array>
#include <limits>
#include <optional>

#include "rover/model/geometry.hpp"
#include "rover/hw/sensor_frame.hpp"

namespace rover::estimator {

struct EstimatorOptions {
  model::Geometry geometry;
  /// Sensor models (the simulator's defaults); per-sample sigma = density / sqrt(dt).
  double gyro_noise_density_radps_rthz = 2.44e-4;
  double accel_noise_density_mps2_rthz = 1.72e-3;
  /// Extra tilt-measurement sigma for accelerometer bias and unmodelled acceleration [rad].
  double tilt_bias_sigma_rad = 0.004;
  double joint_encoder_sigma_rad = 0.002;
  bool use_joint_encoders = true;  ///< use them when the frame has valid ones
  /// Rate process: density [rad/s^2/sqrt(Hz)] and decay time constant [s].
  double rate_process_density = 4.0;
  double rate_time_constant_s = 0.3;
  /// Pseudo-measurement sigma during a pod IMU dropout [rad/s].
  double dropout_pseudo_sigma_radps = 0.1;
  /// Extra random walk of alpha and beta during a pod IMU dropout [rad/sqrt(s)].
  double dropout_angle_density = 0.15;
  /// Chi-square gates (p = 0.001) for 1, 2 and 3 measured components.
  std::array<double, 3> gate_chi2{10.83, 13.82, 16.27};
  int gate_reset_after = 40;  ///< consecutive rejections that re-open the covariance
  double gate_reset_sigma_rad = 0.35;  ///< sigma added to alpha and beta when re-opening
  double initial_sigma_rad = 0.35;
  double initial_rate_sigma_radps = 0.5;
  /// Optional initial configuration (e.g. a deliberately wrong one in tests); default:
  /// solved from the first valid samples.
  std::optional<model::Configuration> initial_guess;
  double gamma_min_speed_mps = 0.03;
  double gamma_jump_rad = 0.25;
  /// Random-walk prior on the common rotation of all axle velocities, as the spread of
  /// the a_j [m/s] that counts as informative (gain spread^2 / (spread^2 + sigma^2) per
  /// update). Larger: more robust against slip in closed loop, but slower through the
  /// common rotation on steps (step40 open loop: 1.3 deg RMS at 0.02, 4.8 at 0.1).
  double gamma_common_sigma_mps = 0.02;
  /// Time constant [s] of the weak absolute anchor of the common rotation toward
  /// "the end pods parallel to their ground" (their mean gamma = 0), acting along the common direction
  /// only; infinity (default) = off. See the observer section above.
  double gamma_level_time_constant_s = std::numeric_limits<double>::infinity();
  /// Weight of the along-track (speed) component of each axle's velocity residual
  /// relative to the across-track one; < 1 discounts slip-corrupted speeds.
  double gamma_along_weight = 1.0;
  double gamma_smoothing = 0.7;  ///< first-order gain per update, in (0, 1]
  /// Inertial velocity of O (docs/ESTIMATOR.md "Inertial velocity"): the body
  /// accelerometer's specific force integrated in the level frame, fused with the wheel
  /// odometry of the pods that do not slip. Off by default: measured in closed loop it
  /// made step40 worse (docs/ESTIMATOR.md); kept as an option for the next attempt.
  bool inertial_velocity = false;
  /// Weight of the inertial velocity as a prior on v_O in the contact solve, relative
  /// to one pod's wheel speed (1).
  double inertial_weight = 0.7;
  /// A pod slips when its wheel speed departs from the inertial prediction of its axle
  /// speed by more than this plus `slip_fraction` of its speed [m/s].
  double slip_threshold_mps = 0.03;
  double slip_fraction = 0.15;
  /// Along-track weight of a slipping pod's wheel speed (a non-slipping pod has 1).
  double slip_along_weight = 0.02;
  /// Time constants [s] pulling the inertial velocity toward the odometric solution
  /// while no pod slips, and while some does (its drift bound), and of the inertial
  /// acceleration bias estimate.
  double inertial_tau_s = 0.4;
  double inertial_tau_slip_s = 3.0;
  double inertial_bias_tau_s = 4.0;
  double body_tilt_gain = 0.02;   ///< complementary filter gain (accel vs gyro)
  /// The accelerometers measure the motion acceleration of their points too (a real
  /// IMU; the simulator's default): tilt updates compare the pod with the body sample
  /// of the same instant, corrected for the pod's centripetal acceleration, with a
  /// sigma widened by angular acceleration and impacts. false: gravity-only model.
  bool tilt_motion_model = true;
};

/// Estimate for one end pod.
struct PodEstimate {
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
  double alpha_rate_radps = 0.0;
  double beta_rate_radps = 0.0;
  double gamma_rad = 0.0;
  /// Covariance of [alpha, beta, alpha_rate, beta_rate], row-major 4x4.
  std::array<double, 16> covariance{};
  bool in_contact = true;
  bool imu_valid = false;  ///< the pod IMU contributed to this update
};

struct EstimatorOutput {
  double stamp_s = 0.0;
  bool initialized = false;
  PodEstimate front;
  PodEstimate rear;
  double gamma0_rad = 0.0;
  bool central_in_contact = true;
  double body_pitch_rad = 0.0;  ///< from the body IMU (+ nose down)
  double body_roll_rad = 0.0;
  /// The same numbers in the model's input struct.
  model::Configuration configuration;
  /// Sagittal velocity of O (forward, up) in the level heading frame, by-product of the
  /// contact observer [m/s].
  std::array<double, 2> v_O_H_mps{};
  /// Inertial velocity of O (forward, up) in the level heading frame [m/s].
  std::array<double, 2> v_inertial_H_mps{};
  /// Per pod [central, front, rear]: wheel speed minus the axle's speed along its path
  /// (the estimated longitudinal slip, + = wheels faster) [m/s], and the slip flag.
  std::array<double, 3> slip_mps{};
  std::array<bool, 3> slipping{};
  /// 1-sigma uncertainty of gamma per pod [central, front, rear] [rad].
  std::array<double, 3> gamma_sigma_rad{};
  long gated_updates = 0;  ///< measurement updates rejected by the gates so far

  [[nodiscard]] const PodEstimate& pod(int j) const { return j == 1 ? front : rear; }
  [[nodiscard]] PodEstimate& pod(int j) { return j == 1 ? front : rear; }
};

class Estimator {
 public:
  explicit Estimator(EstimatorOptions options = {});

  /// Consumes one frame; returns the estimate after it. Invalid or missing sensors are
  /// skipped (see the header comment); non-finite samples count as invalid.
  const EstimatorOutput& Update(const hw::SensorFrame& frame);

  [[nodiscard]] const EstimatorOutput& Output() const { return out_; }
  /// Forgets everything; the next frame initialises again.
  void Reset();

 private:
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  using Mat4 = Eigen::Matrix<double, 4, 4>;
  struct PodFilter {
    Vec4 x = Vec4::Zero();
    Mat4 P = Mat4::Identity();
    bool initialized = false;
    int rejected_in_a_row = 0;
  };

  template <int M>
  bool Correct(PodFilter& f, const Eigen::Matrix<double, M, 1>& innovation,
               const Eigen::Matrix<double, M, 4>& H, const Eigen::Matrix<double, M, M>& R);
  void InitPod(int j, const hw::SensorFrame& frame, const Eigen::Vector3d& u_B);
  void UpdatePod(int j, const hw::SensorFrame& frame, double dt, bool body_ok,
                 const Eigen::Vector3d& u_B);
  void UpdateGamma(const hw::SensorFrame& frame, bool body_ok);
  void Publish(double stamp_s);

  EstimatorOptions options_;
  std::array<PodFilter, 3> pods_;  ///< [1], [2] used
  Eigen::Vector3d g_B_ = Eigen::Vector3d::UnitZ();  ///< filtered unit "up" in B
  Eigen::Vector3d u_B_raw_ = Eigen::Vector3d::UnitZ();  ///< this frame's unit specific force
  double raw_body_norm_ = 9.81;
  bool raw_body_ok_ = false;
  std::array<Eigen::Vector3d, 3> w_P_prev_{};
  std::array<bool, 3> w_P_prev_ok_{};  ///< the last frame had a valid pod gyro sample
  bool body_tilt_init_ = false;
  Eigen::Vector3d w_B_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 3> w_P_{};
  std::array<bool, 3> imu_ok_{};
  Eigen::Vector2d v_O_H_ = Eigen::Vector2d::Zero();
  bool v_init_ = false;
  Eigen::Vector2d v_I_ = Eigen::Vector2d::Zero();     ///< inertial velocity of O in H
  Eigen::Vector2d a_bias_H_ = Eigen::Vector2d::Zero();  ///< its acceleration bias
  std::array<double, 3> slip_{};
  std::array<bool, 3> slipping_{};
  std::array<double, 3> gamma_sigma_{};
  std::array<double, 3> gamma_{};
  std::array<double, 3> eps_{};  ///< elevation of each axle's velocity in H
  bool central_contact_ = true;
  EstimatorOutput out_;
};

}  // namespace rover::estimator
