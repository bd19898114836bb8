#pragma once
// Passive-joint and contact-angle estimator (issue 4). Pure: no DDS, no clocks; one
// Update() per SensorFrame (200 Hz), no allocation after construction.
//
// Joint angles: one 4-state Kalman filter per end pod j = 1, 2,
//   x = [alpha, beta, alpha_rate, beta_rate]   (R_BP = Ry(alpha) Rx(beta), MODEL.md)
//  * predict: constant rate, the rates a first-order Gauss-Markov process
//    (x_rate' = -x_rate / tau + w), so that without rate information they decay to zero
//    instead of integrating the last rate forever;
//  * rate update from the two gyros: the pod's angular velocity relative to the body,
//    in P, is w_rel = w_P - R_BP^T w_B = (beta', alpha' cos beta, -alpha' sin beta), so
//    z = [w_rel.y cos(beta) - w_rel.z sin(beta), w_rel.x] measures [alpha', beta'];
//  * tilt update from the two accelerometers: at quasi-static motion both measure the
//    same gravity, so the pod's unit specific force equals R_BP(alpha, beta)^T times the
//    body's (unit vector; innovation taken in the tangent plane of the prediction, 2 dof,
//    analytic Jacobian);
//  * optional joint-encoder update z = [alpha, beta];
//  * every update is gated by its Mahalanobis distance (chi-square, p = 0.001); a run
//    of consecutive rejections (the filter, not the sensor, is wrong) re-opens the
//    covariance so that the filter recovers instead of locking out good data;
//  * pod IMU dropout: no rate or tilt update. Instead a weak pseudo-measurement says the
//    pod keeps its world attitude apart from heading (an end pod resting on the ground
//    only tilts when the ground under it does), so alpha follows the body's pitch
//    motion; the covariance grows while it lasts and the first tilt update after it
//    pulls the estimate back. Body IMU dropout: prediction only.
//  * initialisation from the first valid samples: alpha, beta solved from the tilt
//    difference (or taken from the encoders), or a caller's guess.
//
// Contact angles gamma_j (observer; MODEL.md: R_PK = Ry(gamma), x_K = traction
// direction = tangent of the wheel-centre path): the axle midpoint Cj moves along x_Kj
// at the rolling speed s_j = R ((wR + wL) / 2 + pitch rate of pod j) (no slip; the
// encoders measure the wheels relative to their pod). In a heading-aligned level frame
// H (from the body's tilt), v_Cj = v_O + a_j with a_j = R_HB (w_B x p_OCj + R_BP (w_rel x
// p_JC)) known from the gyros and the joint estimates. Unknowns [v_O (2), eps_0..2]
// (eps_j = elevation of v_Cj) solve v_O + a_j = s_j (cos eps_j, sin eps_j) for the
// in-contact pods by Gauss-Newton from the previous solution, with weak priors on it.
// The common rotation of all axle velocities is only observable through the spread of
// the a_j (the vehicle deforming); a prior of noise-level information along it keeps
// gyro bias from turning it while the vehicle translates rigidly, so gamma is in effect
// integrated through the transitions. The end pods are always in contact (the plant
// keeps them down); the central pod counts as in contact when its rolling speed matches
// the speed of its axle implied by the end pods. gamma_j = elevation(x_Pj) - eps_j,
// smoothed (first order) except that a jump larger than `gamma_jump_rad` is taken at
// once (a wheel meeting a riser). Slip corrupts this observer in proportion to the slip
// speed; at rest everything is held.
//
// Closed loop (wheel rates from rover::model::InverseVelocity on this estimate;
// test estimator_closed_loop_test.cpp): the common rotation has no absolute reference, and
// with the default priors a slip-induced speed mismatch between the pods (the model's
// rates on a slightly wrong gamma) is fitted as a common rotation through the tiny
// a_j spread, which makes the rates worse: a positive feedback (flat, seed 3: gamma
// 0.3 rad after 1 s). Two optional remedies: a stronger common-rotation random walk
// (`gamma_common_sigma_mps`) and a weak absolute anchor toward "the END pods lie
// parallel to their ground" along the common direction only
// (`gamma_level_time_constant_s`; per update a quadratic prior of weight sigma^2 dt / tau
// on phi |c|, phi = mean over the end pods of eps_j - elev(x_Pj), c the common-rotation
// direction, so that without information the common mode decays with time constant tau
// and differential gamma is not biased). The end pods hang on their pitch joints and on
// uniform ground stay within ~1 deg of parallel to it whatever the body does; the
// central pod is rigid with the body, whose pitch over the ground is free (a level body
// on the ramp has gamma0 = -15 deg), so it is left out of the anchor. sigma = 0.1 m/s,
// tau = 1 s hold flat ground in closed loop (0.3 deg RMS, seeds 1..3, straight and
// turning) but cost the step40 open-loop run its 2 deg (4.8 deg RMS); the defaults keep
// the step behaviour (the vehicle uses sigma 0.1 m/s, tau 1.5 s). Path elevations eps_j
// are kept within +-100 deg (a wheel-centre path over a height profile runs forward):
// without that a slipping pod's backward velocity flipped gamma by half a turn and the
// closed loop stalled at risers.
//
// This observer reads speeds, so slip corrupts it. The vehicle keeps its own rates
// admissible by laying the commanded forward velocity onto the central pod's ground
// (rover::model::AlongCentralGround): with that, closed loop on the vehicle's settings,
// gamma is ~2 deg RMS on the ramp and the rover climbs ramp, step and stairs on its
// own estimate (20 of 20 seeds each); over the step and the stairs gamma is still
// 13-39 deg RMS off, from the second or so after each riser contact, when the model's
// rates on the lagging estimate make every wheel slip (docs/BENCHMARKS.md).
#include <Eigen/Core>

#include <array>
#include <limits>
#include <optional>

#include "rover/model/geometry.hpp"
#include "rover/sim/sensor_frame.hpp"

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
  const EstimatorOutput& Update(const sim::SensorFrame& frame);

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
  void InitPod(int j, const sim::SensorFrame& frame, const Eigen::Vector3d& u_B);
  void UpdatePod(int j, const sim::SensorFrame& frame, double dt, bool body_ok,
                 const Eigen::Vector3d& u_B);
  void UpdateGamma(const sim::SensorFrame& frame, bool body_ok);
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
