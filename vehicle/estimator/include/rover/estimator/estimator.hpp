#pragma once
// Passive-joint and contact-angle estimator. Pure: no DDS, no clocks; one Update() per
// SensorFrame (200 Hz), no allocation after construction. It knows only the sensors
// (IMUs, wheel encoders, optional joint encoders) and the vehicle's geometry.
//  * alpha, beta per end pod: a 4-state Kalman filter each (gyro rates, accelerometer
//    tilt with the motion model of the IMUs' points, optional joint encoders, gates);
//  * gamma per pod (default): the direction of each axle's velocity v_O + a_j, with v_O
//    a strap-down inertial velocity fused with the wheel speeds of the pods that do not
//    slip (4-state Kalman filter); option: the odometric contact observer (wheel speeds
//    only, priors on the common rotation and a weak level anchor); the common rotation
//    held by a level anchor of the end pods and by the terrain trace (the direction of
//    the ground the pods ahead rolled over, where the following axle now is);
//  * per pod: a slip estimate, the slip flag and the gamma uncertainty (outputs).
// Design and the reasons for each choice: docs/ESTIMATOR.md; the measurements:
// docs/BENCHMARKS.md "Estimator".
#include <Eigen/Core>

#include <array>
#include <limits>
#include <optional>

#include "rover/common/status.hpp"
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
  int gate_reset_after = 40;           ///< consecutive rejections that re-open the covariance
  double gate_reset_sigma_rad = 0.35;  ///< sigma added to alpha and beta when re-opening
  double initial_sigma_rad = 0.35;
  double initial_rate_sigma_radps = 0.5;
  /// Optional initial configuration (e.g. a deliberately wrong one in tests); default:
  /// solved from the first valid samples.
  std::optional<model::Configuration> initial_guess;
  double gamma_min_speed_mps = 0.03;
  double gamma_jump_rad = 0.25;
  /// With the inertial velocity: a pod's path direction is held while its axle velocity
  /// v_O + a_j is a small share of |v_O| + |a_j| (a small difference of large velocities:
  /// an end pod all but standing while the body pivots about it), from a share below
  /// `enter` until it is above `exit`; enter = 0 never holds (docs/ESTIMATOR.md "Inertial
  /// velocity", the sweep in docs/BENCHMARKS.md "IMUs out of the box").
  double gamma_ill_conditioned_enter_share = 0.2;
  double gamma_ill_conditioned_exit_share = 0.5;
  /// Random-walk prior on the common rotation of all axle velocities, as the spread of
  /// the a_j [m/s] that counts as informative (gain spread^2 / (spread^2 + sigma^2) per
  /// update). Larger: more robust against slip in closed loop, but slower through the
  /// common rotation on steps (docs/BENCHMARKS.md "Alternatives measured against the
  /// defaults").
  double gamma_common_sigma_mps = 0.02;
  /// Time constant [s] of the weak absolute anchor of the common rotation toward
  /// "the end pods parallel to their ground" (their mean gamma = 0), acting along the common direction
  /// only; infinity (default) = off. See the observer section above.
  double gamma_level_time_constant_s = std::numeric_limits<double>::infinity();
  /// Weight of the along-track (speed) component of each axle's velocity residual
  /// relative to the across-track one; < 1 discounts slip-corrupted speeds.
  double gamma_along_weight = 1.0;
  double gamma_smoothing = 0.7;  ///< first-order gain per update, in (0, 1]
  /// Inertial velocity of O (docs/ESTIMATOR.md "Inertial velocity"): a strap-down
  /// velocity of O in the sagittal plane of the level heading frame (body accelerometer,
  /// gyro-propagated attitude), fused in a 4-state Kalman filter [v (2), accel bias (2)]
  /// with the wheel speeds of the pods that do not slip (gated against the inertial
  /// prediction); every moving pod's path direction is then the direction of v_O + a_j.
  /// Needs accelerometers that measure the motion (`tilt_motion_model`); off with the
  /// gravity-only model.
  bool inertial_velocity = true;
  /// A pod slips when its wheel speed departs from the inertial prediction of its axle
  /// speed by more than this plus `slip_fraction` of its speed plus 3 sigma of the
  /// prediction [m/s].
  double slip_threshold_mps = 0.02;
  double slip_fraction = 0.08;
  /// Wheel-speed measurement sigma of a pod that rolls [m/s].
  double wheel_speed_sigma_mps = 0.15;
  /// Process noise of the inertial velocity [m/s^2/sqrt(Hz)] (accelerometer noise, the
  /// sample timing at impacts, the tilt error's change) and of the acceleration bias
  /// [m/s^2/sqrt(s)] (accelerometer drift plus g times the gyro-propagated tilt drift).
  double inertial_accel_density = 0.02;
  double inertial_bias_density = 0.04;
  /// Weak anchor of the vertical velocity: an end pod whose path direction is within
  /// `inertial_anchor_gate_rad` of its own x axis is taken as parallel to its ground,
  /// with this sigma on the normal component of its axle velocity [m/s].
  double inertial_anchor_sigma_mps = 0.2;
  double inertial_anchor_gate_rad = 0.14;
  /// Signs of non-uniform ground under the vehicle (docs/ESTIMATOR.md): while the kink
  /// between the end pods (difference of their x-axis elevations) is below
  /// `inertial_anchor_kink_max_rad`, the anchor's variance grows by
  /// (1 + (kink / inertial_anchor_kink_rad)^2), and a pod whose path direction departs
  /// from the central pod's by more than `inertial_anchor_path_gate_rad` is left out [rad].
  double inertial_anchor_kink_rad = 0.02;
  double inertial_anchor_kink_max_rad = 0.2;
  double inertial_anchor_path_gate_rad = 0.1;
  /// A pod's own kink against the central pod, times this, weighs it in place of the
  /// end pods' kink where that is smaller (the pod shares the central pod's plane).
  double inertial_anchor_central_kink_scale = 5.0;
  /// The inertial velocity lost (docs/ESTIMATOR.md "Losing the inertial velocity"): for
  /// this long [s] while the wheels turn, either every pod slips against the inertial
  /// prediction or every pod's path departs from its own x axis by more than
  /// `inertial_lost_gamma_rad` (no ground the courses have puts all three pods on a face
  /// at once). Then the velocity starts again from the wheels, along the pods' x axes.
  double inertial_lost_after_s = 1.0;
  double inertial_lost_gamma_rad = 0.35;
  /// Terrain-trace anchor (docs/ESTIMATOR.md "The terrain trace"): the path directions
  /// of the pods ahead (front; central for the rear pod), recorded against an
  /// along-track coordinate integrated from the fused horizontal velocity, give the
  /// tangent a following pod's axle moves along where the trace is uniform around it
  /// (n_trace . (v_O + a_j) = 0, this sigma per sample [m/s]). Straight and on gentle
  /// turns (trace_offset_tolerance_m). Needs the inertial velocity.
  bool terrain_trace = true;
  double trace_sigma_mps = 0.05;
  /// Half-width of the window around the following axle in which the traced direction
  /// must be uniform (registration uncertainty plus margin) [m], and that uniformity
  /// (largest minus smallest traced direction in the window) [rad].
  double trace_window_m = 0.08;
  double trace_uniform_rad = 0.03;
  /// Largest normal velocity of a following axle against the trace that is still used
  /// (besides the chi-square gate) [m/s].
  double trace_gate_mps = 0.03;
  /// A following pod over uniform traced ground takes the traced direction as its path
  /// direction for gamma, not its axle's velocity direction (which a slow axle, an
  /// impact's bounce or a sinking wheel turns; docs/ESTIMATOR.md "The terrain trace").
  bool trace_holds_gamma = true;
  /// The trace is recorded while the vehicle stands on one plane: the end pods' x axes
  /// parallel within this [rad], the central axle on the chord of the end axles within
  /// this [m], the three axles' path directions parallel within this [rad].
  double trace_plane_kink_rad = 0.02;
  double trace_plane_offset_m = 0.01;
  double trace_plane_path_rad = 0.05;
  /// A following axle uses a traced bin only where it passes within this of where the
  /// bin was traced, across its heading [m] (on a steady turn the rear axle follows
  /// the front axle's circle; the central axle runs inside it; an assumed quarter of a
  /// wheel's width), and where the heading turned since then changes the traced
  /// direction on the traced plane (its slope along and across) by no more than this
  /// [rad]. The trace is forgotten after this long at rest [s] (the rover may have been
  /// moved).
  double trace_offset_tolerance_m = 0.06;
  double trace_turned_slope_rad = 0.01;
  double trace_reset_after_rest_s = 10.0;
  /// Time constant [s] of the accelerometer's correction of the inertial attitude (only
  /// when the specific force, less a turn's centripetal part, is within 2 % of g, the
  /// fused velocity is steady and the body does not tilt).
  double inertial_tilt_time_constant_s = 5.0;
  double body_tilt_gain = 0.02;  ///< complementary filter gain (accel vs gyro)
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
  /// Per pod [central, front, rear]: the terrain-trace anchor held its path direction
  /// in this update (docs/ESTIMATOR.md "The terrain trace").
  std::array<bool, 3> trace_anchored{};
  long gated_updates = 0;  ///< measurement updates rejected by the gates so far
  /// Times the inertial velocity was lost and started again from the wheels so far
  /// (EstimatorOptions::inertial_lost_after_s).
  long inertial_restarts = 0;

  /// j = model::kFrontPod (1) or model::kRearPod (2).
  [[nodiscard]] const PodEstimate& pod(int j) const {
    ROVER_CHECK(j == 1 || j == 2, "EstimatorOutput::pod: j must be 1 (front) or 2 (rear)");
    return j == 1 ? front : rear;
  }
  [[nodiscard]] PodEstimate& pod(int j) {
    ROVER_CHECK(j == 1 || j == 2, "EstimatorOutput::pod: j must be 1 (front) or 2 (rear)");
    return j == 1 ? front : rear;
  }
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

  // The joint filters of the end pods (src/pod_filter.cpp).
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
  void NoteSpecificForceChanges(const hw::SensorFrame& frame, double dt);
  void UpdatePod(int j, const hw::SensorFrame& frame, double dt, bool body_ok, const Eigen::Vector3d& u_B);
  /// The steps of UpdatePod on one pod's filter f: the prediction, the rate update, and
  /// the absolute references (the tilt with the motion model or gravity-only, the joint
  /// encoders), each of these returning false when its gate rejected it.
  void PredictPod(PodFilter& f, double dt) const;
  void CorrectPodRates(PodFilter& f, const hw::ImuSample& imu, bool pod_gyro_ok, const Eigen::Matrix3d& R_BP,
                       double dt, double dt_noise);
  bool CorrectTiltMotion(int j, PodFilter& f, const hw::ImuSample& imu, const Eigen::Matrix3d& R_BP,
                         bool prev_gyro_ok, double dt, double dt_noise);
  bool CorrectTiltGravity(PodFilter& f, const Eigen::Vector3d& u_P, double dt_noise);
  bool CorrectJoints(PodFilter& f, const hw::JointEncoderSample& enc);

  // What both contact-angle designs share: the axle kinematics (src/axle_kinematics.cpp)
  // and the gamma smoothing (src/estimator_internal.hpp).
  /// Per pod [central, front, rear], in the level heading frame H: the sagittal velocity
  /// of the axle midpoint relative to O (a_j), the elevation of the pod's x axis, and
  /// the rolling-speed term of the pod's absolute pitch rate [m/s].
  struct AxleKinematics {
    std::array<Eigen::Vector2d, 3> a;
    std::array<double, 3> elev{};
    std::array<double, 3> pitch_speed_mps{};
    std::array<double, 3> x_m{};  ///< position of the axle from O: forward, up [m]
    std::array<double, 3> z_m{};
    /// The slope across the heading of the plane the pod's wheels stand on (its x-y
    /// plane), rise to the left per metre.
    std::array<double, 3> cross_slope{};
    /// Each pod's attitude in H (the central pod's is the body's).
    std::array<Eigen::Matrix3d, 3> R_HP{};
  };
  [[nodiscard]] AxleKinematics Axles(const Eigen::Matrix3d& R_HB, const Eigen::Vector3d& w_B) const;
  /// Gamma of pod j toward its measurement: first order, or at once beyond gamma_jump_rad.
  void SmoothGamma(std::size_t j, double meas);

  // The odometric contact observer (src/odometric_observer.cpp).
  void UpdateGamma(const hw::SensorFrame& frame, bool body_ok);
  /// The odometric design's gamma and gamma sigma of pod j, from the solved v_O and eps_j.
  void UpdateOdometricGamma(std::size_t j, const Eigen::Vector2d& a_j, double s_j, double elev_j,
                            double dt_g);

  // The inertial velocity and the path directions it gives (src/inertial_filter.cpp).
  void UpdateGammaInertial(const hw::SensorFrame& frame, double dt);
  /// The steps of UpdateGammaInertial: the inertial filter (xi_, Pi_) and attitude (g_I_),
  /// its updates (wheel speeds, zero velocity, the level and the terrain-trace anchors),
  /// then per pod the path direction, gamma and its sigma, and the trace's recording.
  void InitInertial(const std::array<double, 3>& s);
  /// Pi_ (and what follows it: acc_lp_, common_var_m2ps2_) as at the start.
  void StartInertialCovariance();
  void PredictInertial(const hw::ImuSample& imu, const Eigen::Matrix3d& R_HB, double dt);
  void CorrectInertial(const Vec4& H, double nu, double r2);
  /// Unit direction of axle j's velocity v_O + a_j, turned forward (the held path
  /// direction where the axle stands), and that velocity's magnitude [m/s].
  [[nodiscard]] Eigen::Vector2d AxleTangent(const AxleKinematics& axles, std::size_t j, double* speed) const;
  /// The same for any velocity v_C of axle j.
  [[nodiscard]] Eigen::Vector2d ForwardTangent(const Eigen::Vector2d& v_C, std::size_t j,
                                               double* speed) const;
  void ZeroVelocityUpdate();
  void FuseWheelSpeeds(const AxleKinematics& axles, const std::array<double, 3>& s);
  void ApplyLevelAnchor(const AxleKinematics& axles);
  void ApplyTraceAnchor(const AxleKinematics& axles);
  /// Counts the time the inertial velocity looks lost (every pod slipping, or every
  /// pod's path far from its x axis) and, after inertial_lost_after_s, restarts it from
  /// the wheel speeds s along the pods' x axes.
  void GuardInertialVelocity(const AxleKinematics& axles, const std::array<double, 3>& s, double dt);
  void RestartInertialVelocity(const AxleKinematics& axles, const std::array<double, 3>& s, bool paths_known);
  void CorrectInertialAttitude(const hw::ImuSample& imu, const Eigen::Vector2d& v_prev, double dt);
  void UpdateInertialGamma(std::size_t j, const AxleKinematics& axles, const Eigen::Matrix2d& Pv,
                           double dt_g);
  /// The end pods' accelerations from their own IMUs (a_C_H_mps2_).
  void NotePodAccelerations(const hw::SensorFrame& frame, const AxleKinematics& axles);
  /// Axle j's velocity the path direction is taken from: v_O + a_j, unless the pod's own
  /// accelerometer did not feel the change since the previous frame.
  [[nodiscard]] Eigen::Vector2d FeltAxleVelocity(std::size_t j, const Eigen::Vector2d& v_C, double dt);
  /// Forgets each axle's velocity history: the previous felt velocity and whether its
  /// direction was held as ill-conditioned (after a gap, a restart, a reset).
  void ForgetAxleVelocities();
  void UpdateInertialGammaSigma(std::size_t j, const Eigen::Vector2d& n, double speed,
                                const Eigen::Matrix2d& Pv, double dt_g);
  void RecordPlaneTrace(const AxleKinematics& axles);
  /// Forgets the terrain trace and this update's findings on it.
  void ResetTrace();
  /// Forgets this update's terrain-trace findings (trace_found_, trace_anchored_).
  void ClearTraceAnchors();

  // The output (src/estimator.cpp, with the constructor, Reset and Update).
  void Publish(double stamp_s);

  /// The terrain trace (src/terrain_trace.cpp; docs/ESTIMATOR.md "The terrain trace"):
  /// per tracing pod (central, front) a ring of along-track bins (kTraceBinM wide), each
  /// with the traced path directions it saw, the heading, the position in the odometric
  /// plane and the traced plane's slope across the heading; and the coordinates they are
  /// recorded against: the along-track position of O, the heading, O's position in that
  /// plane, the time at rest.
  class TerrainTrace {
   public:
    explicit TerrainTrace(const EstimatorOptions& options);
    /// Forgets every sample, and the coordinates start again from zero.
    void Reset();
    /// One prediction step of the coordinates: O moves on along the track by
    /// dt * v_forward_mps, the heading turns by dt * yaw_rate_radps (both in H).
    void Advance(double dt, double v_forward_mps, double yaw_rate_radps);
    /// Time at rest: the trace is forgotten after trace_reset_after_rest_s (the rover
    /// may have been moved); EndRest restarts the count.
    void CountRest(double dt);
    void EndRest() { rest_time_s_ = 0.0; }
    /// Records path direction eps in pod `pod`'s trace (0 central, 1 front) at the
    /// along-track position of O plus x_from_O_m, with the traced plane's slope across
    /// the heading (rise to the left per metre).
    void Record(std::size_t pod, double x_from_O_m, double eps, double cross_slope);
    /// The traced direction at the along-track position of O plus x_from_O_m from pod
    /// `pod`'s trace, if it is uniform over the window around it, the axle passes where
    /// it was traced (trace_offset_tolerance_m) and the heading turned since then does
    /// not change it (trace_turned_slope_rad).
    [[nodiscard]] bool Direction(std::size_t pod, double x_from_O_m, double* eps) const;

   private:
    struct TraceBin {
      long index = std::numeric_limits<long>::min();  ///< along-track bin it holds
      double eps_min = 0.0;
      double eps_max = 0.0;
      double eps_sum = 0.0;
      /// Of the latest sample: the heading (cos, sin), where it was traced in the
      /// odometric plane [m], and the traced plane's slopes along that heading (tan of
      /// the direction) and across it (rise to the left per metre).
      double cos_heading = 1.0;
      double sin_heading = 0.0;
      double x_m = 0.0;
      double y_m = 0.0;
      double slope = 0.0;
      double cross_slope = 0.0;
      int n = 0;
    };
    [[nodiscard]] bool SameGround(const TraceBin& b, double x_m, double y_m, double c, double s) const;
    static constexpr int kTraceBins = 256;
    static constexpr double kTraceBinM = 0.01;
    double window_m_;                                         ///< trace_window_m
    double uniform_rad_;                                      ///< trace_uniform_rad
    double offset_tolerance_m_;                               ///< trace_offset_tolerance_m
    double turned_slope_tan_;                                 ///< tan(trace_turned_slope_rad)
    double reset_after_rest_s_;                               ///< trace_reset_after_rest_s
    std::array<std::array<TraceBin, kTraceBins>, 2> bins_{};  ///< [central, front]
    double track_x_m_ = 0.0;                                  ///< along-track position of O [m]
    double heading_rad_ = 0.0;                                ///< integrated yaw [rad]
    double x_O_m_ = 0.0;  ///< O in the odometric plane (heading 0 along x) [m]
    double y_O_m_ = 0.0;
    double rest_time_s_ = 0.0;  ///< time at rest so far [s]
  };

  EstimatorOptions options_;
  std::array<PodFilter, 3> pods_;                       ///< [1], [2] used
  Eigen::Vector3d g_B_ = Eigen::Vector3d::UnitZ();      ///< filtered unit "up" in B
  Eigen::Vector3d u_B_raw_ = Eigen::Vector3d::UnitZ();  ///< this frame's unit specific force
  double raw_body_norm_ = 9.81;
  bool raw_body_ok_ = false;
  bool body_gyro_ok_ = false;  ///< this frame has a valid body gyro sample
  std::array<Eigen::Vector3d, 3> w_P_prev_{};
  std::array<bool, 3> w_P_prev_ok_{};  ///< the last frame had a valid pod gyro sample
  /// Each IMU's specific force in the last frame [body, front, rear], whether it was
  /// valid, and this frame's change of it: what the alignment of IMUs sampled apart may
  /// have got wrong (CorrectTiltMotion).
  std::array<Eigen::Vector3d, 3> f_prev_{};
  std::array<bool, 3> f_prev_ok_{};
  std::array<double, 3> f_change_mps2_{};
  /// The frame's oldest IMU sample age over its period, 0..1 (ImuAligner brought the
  /// others to it): how far apart the IMUs may have sampled.
  double imu_age_fraction_ = 0.0;
  bool body_tilt_init_ = false;
  Eigen::Vector3d w_B_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 3> w_P_{};
  std::array<bool, 3> imu_ok_{};       ///< the pod IMU passed this frame (gyro and accelerometer)
  std::array<bool, 3> pod_gyro_ok_{};  ///< this frame has a valid pod gyro sample
  Eigen::Vector2d v_O_H_ = Eigen::Vector2d::Zero();
  bool v_init_ = false;
  Eigen::Vector2d v_I_ = Eigen::Vector2d::Zero();  ///< inertial velocity of O in H
  /// The inertial filter: x = [v_O (2), acceleration bias (2)] in H, its covariance, the
  /// inertial attitude (unit up in B, gyro-propagated) and the fused acceleration.
  Vec4 xi_ = Vec4::Zero();
  Mat4 Pi_ = Mat4::Identity();
  Eigen::Vector3d g_I_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector2d acc_lp_ = Eigen::Vector2d::Zero();
  bool inertial_init_ = false;
  double inertial_lost_s_ = 0.0;  ///< how long the inertial velocity has looked lost [s]
  /// A frame that was not continuous (hw::SensorFrame::continuous) came since the
  /// inertial velocity was last usable: it starts again from the wheels.
  bool inertial_gap_ = false;
  std::array<double, 3> slip_{};
  std::array<bool, 3> slipping_{};
  std::array<double, 3> gamma_sigma_{};
  /// Variance of the common rotation (vertical velocity in H) that only the level anchor
  /// and rest observe [m^2/s^2]: what gamma_sigma_ reports (docs/ESTIMATOR.md).
  double common_var_m2ps2_ = 0.0;
  bool gamma_sigma_init_ = false;
  std::array<double, 3> gamma_{};
  std::array<double, 3> eps_{};  ///< elevation of each axle's velocity in H
  /// Per end pod: the acceleration of Cj in H from its own IMU this frame (sagittal x,
  /// z), and the axle velocity the path direction was last taken from.
  std::array<Eigen::Vector2d, 3> a_C_H_mps2_{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                             Eigen::Vector2d::Zero()};
  std::array<bool, 3> a_C_ok_{};
  std::array<Eigen::Vector2d, 3> v_C_prev_H_mps_{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                                 Eigen::Vector2d::Zero()};
  std::array<bool, 3> v_C_prev_ok_{};
  std::array<int, 3> v_C_unfelt_{};  ///< frames in a row the pod's IMU did not feel its velocity's change
  /// per pod: its axle velocity is a small difference of large ones, its direction held
  std::array<bool, 3> eps_ill_conditioned_{};
  bool central_contact_ = true;
  TerrainTrace trace_;  ///< recorded by the leading pods, anchoring the following ones
  std::array<bool, 3> trace_anchored_{};
  /// Per pod: the traced ground direction around its axle in this update [rad], valid
  /// where trace_found_ is set.
  std::array<double, 3> trace_eps_{};
  std::array<bool, 3> trace_found_{};
  EstimatorOutput out_;
};

}  // namespace rover::estimator
