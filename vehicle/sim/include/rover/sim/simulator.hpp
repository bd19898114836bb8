#pragma once
// Quasi-static kinematic plant of the articulated six-wheel rover over a terrain course
// (docs/TERRAIN.md "The plant"). It is the independent check of the kineto-static
// model: it uses only the mechanism's geometry data (rover/model/geometry.hpp), never
// the reciprocal-screw model; its one use of the model library is the paper's statics of
// a step climb (eq. 11), for its climb limit.
//
// How a step is solved (all of it sagittal, plus a per-pod roll):
//  * Wheel-centre paths. For each wheel track (left, right) the set of positions where a
//    wheel of radius R touches the ground without penetrating it is the track's profile
//    dilated by a disc of radius R (sampled every `path_resolution_m`). A pod's axle
//    midpoint Cj follows the mean of its left and right paths, parametrised by arc
//    length s. Rolling without slip moves Cj along its path by R times the wheels'
//    absolute rotation, i.e. ds = R (dtheta_wheel + dphi_pod), dphi_pod the pod's own
//    pitch change (the encoders measure the wheel relative to its pod); the path's arc
//    length is exactly the rolled distance, also around step edges.
//  * Sagittal loop closure. Unknowns u = (x_O, z_O, theta, alpha1, alpha2, s1, s2, s0):
//    body origin O on the course axis and height, body pitch, pitch joints, path
//    positions. Constraints: C1 = P(s1) and C2 = P(s2) (end pods always on the ground);
//    C0 = P(s0) while the central pod is in contact. The wheel rates give target path
//    positions s_j*; a Gauss-Newton least-squares solve (constraints as stiff
//    penalties) finds the configuration closest to the targets. What the wheels rolled
//    but the mechanism could not follow is the longitudinal slip of that pod.
//  * Regularisers only where the rates leave a choice: rates the mechanism can follow
//    exactly are followed exactly (zero slip). Otherwise a viscous body-pitch damping
//    (body pitch about the central axle is the "squat" freedom a travel fit would use
//    freely) and, while the central pod is lifted, a gravity stand-in (the body sinks at
//    0.1 m/s, slipping the end pods apart) pick the motion.
//  * Central pod unloading. Each step first solves without the central constraint,
//    holding the body pitch (the one free direction when only the end pods carry the
//    body, for pivots at O); if that leaves the central wheel above its path, the
//    central pod is lifted and its wheels spin freely; otherwise the step is re-solved
//    with the central wheel on the ground. Quasi-static: no dynamics, no loads.
//  * Climb limit. An end pod's wheels meeting a face at least R high (the wheel-centre
//    path turns vertical: the face touches the wheel at axle height, so only friction
//    can lift it) start up it only if the paper's eq. 11 on the true pose allows it
//    (model::PodClimb: the push the other two pods' friction can give against the push
//    the pod needs about its pivot). Otherwise the pod stays at the face's foot, the
//    mechanism stalls and the wheels spin. The statics are checked at the foot, where
//    the wheel leaves the ground (eq. 11's moment); once started a pod completes the
//    face. A lower edge lifts the wheel by itself and always passes; the central pod,
//    rigid with the body, is carried up by the end pods' pivots.
//  * Roll. The pod's world roll is asin((zc_left - zc_right) / 2d) at its axle, the
//    body's from the central axle; beta_j = roll_j - roll_body (decoupled from the
//    sagittal solve: a small-roll simplification).
//  * Heading. Yaw rate = mean over in-contact pods of R (wR - wL) / 2d; lateral skid is
//    free (the monocycles cannot follow a yaw of the whole vehicle without it). The
//    terrain is evaluated along the distance travelled (the course axis is unrolled
//    along the rover's track), so turning never leaves the course.
//  * Truth orientations R_WB = Rz(yaw) Ry(theta) Rx(roll_body), R_WPj = R_WB Ry(alpha_j)
//    Rx(beta_j) (MODEL.md "Mechanism") are exact for the mechanism; the IMU samples are
//    generated from them. Accelerometers measure the specific force of their frame's
//    IMU's point (the body's O, a pod's axle midpoint Cj, plus the IMU's lever arm):
//    R^T (a + g), with a
//    the point's acceleration from the plant's own trajectory (the change of the mean
//    velocity over the last two frames, as an integrating IMU reports it), plus bias
//    and the other errors of rover/sim/imu_model.hpp (docs/SENSORS.md: a Bosch BMI088
//    out of the box), each IMU at its mounting (lever arm, rotation, sampling offset).
//
// Deterministic for its seeds: a run's noise comes from one std::mt19937 seeded from
// SimOptions::seed, the IMU units' fixed errors from imu_unit_seed. Step() does not
// allocate.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "rover/model/geometry.hpp"
#include "rover/common/units.hpp"
#include "rover/hw/sensor_frame.hpp"
#include "rover/sim/imu_model.hpp"
#include "rover/sim/terrain.hpp"

namespace rover::sim {

using model::WheelRates;

/// Which sensor a dropout silences.
enum class SensorId { kBodyImu, kFrontImu, kRearImu, kWheelEncoders, kFrontJoints, kRearJoints };

/// The sensor delivers no valid sample for t in [t0_s, t1_s).
struct Dropout {
  SensorId sensor = SensorId::kBodyImu;
  double t0_s = 0.0;
  double t1_s = 0.0;
};

struct SimOptions {
  model::Geometry geometry;
  /// The course; an empty course (no profile) is flat ground.
  TerrainCourse course;
  /// Body origin's start on the course axis; NaN = course.start_x_m.
  double start_x_m = std::numeric_limits<double>::quiet_NaN();
  std::uint32_t seed = 1;            ///< this run's noise and turn-on offsets
  std::uint32_t imu_unit_seed = 1;   ///< the IMU units' own fixed errors (the same hardware)
  double path_resolution_m = 0.002;  ///< sampling of the wheel-centre paths
  bool sensor_noise = true;          ///< false: exact sensors (no noise, no bias)
  ImuNoise imu;                      ///< a BMI088 out of the box (docs/SENSORS.md)
  /// Where each IMU sits [body, front, rear] (the vehicle's config names the same).
  hw::ImuMountings imu_mounting{};
  /// How long before the frame's instant each IMU sampled [s] (<= one frame): three
  /// IMUs read on their own clocks are never sampled together.
  std::array<double, 3> imu_time_offset_s{0.0, 0.002, 0.004};
  bool joint_encoders_enabled = true;
  double joint_encoder_noise_rad = DegToRad(0.1);
  double wheel_encoder_counts_per_rev = 65536.0;
  /// true: the drivers' rate is the change of the quantised angle over the frame (what a
  /// count-differencing motor driver reports); false: the actual rate plus white noise.
  bool wheel_rate_from_counts = true;
  double wheel_rate_noise_radps = 0.002;  ///< with wheel_rate_from_counts = false
  std::vector<Dropout> dropouts;
  /// false: the plant climbs every face its mechanism reaches (no statics).
  bool climb_limit = true;
};

/// The kinder sensors of a rover whose IMUs are calibrated (ImuNoise::Calibrated()),
/// sampled together, with wheel rates as the actual rate plus white noise: for
/// comparison with the default.
void UseCalibratedSensors(SimOptions* options);

/// Slip of one pod: what its wheels commanded minus what the mechanism did.
struct PodSlip {
  double longitudinal_mps = 0.0;  ///< actual minus rolled path speed [m/s] (0 when lifted)
  double yaw_radps = 0.0;         ///< pod's differential yaw rate minus body yaw rate
};

/// Ground truth after a step. Pods indexed j = 0 central, 1 front, 2 rear.
struct GroundTruth {
  double time_s = 0.0;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< body pose (O) in W
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;  ///< body pitch theta (right-handed about y: + nose down)
  double roll_rad = 0.0;   ///< body roll
  std::array<Eigen::Matrix3d, 3> R_WP{Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(),
                                      Eigen::Matrix3d::Identity()};  ///< [0] = R_WB
  model::Configuration config;  ///< alpha, beta, gamma per end pod and gamma0
  std::array<bool, 3> in_contact{true, true, true};
  /// The end pod stands at the foot of a face it cannot climb (SimOptions::climb_limit).
  std::array<bool, 3> climb_blocked{};
  std::array<PodSlip, 3> slip{};
  std::array<Eigen::Vector3d, 3> p_WC{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero()};  ///< axle midpoints
  std::array<double, 3> path_s_m{};                  ///< arc length of each axle midpoint on its path
  double course_x_m = 0.0;                           ///< O on the course axis
  double central_clearance_m = 0.0;                  ///< central wheel above its path (0 in contact)
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();  ///< body angular velocity [rad/s]
  Eigen::Vector3d v_WO_B = Eigen::Vector3d::Zero();  ///< velocity of O, in B [m/s]
  /// Acceleration of each IMU's point (O, C1, C2 plus its lever arm) in W that the
  /// accelerometers saw [m/s^2].
  std::array<Eigen::Vector3d, 3> a_W{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Zero()};
  /// The wheel rates (model wheel order) that would have rolled without slip for the
  /// motion of the last step: an in-contact pod's rolled path progress (arc length
  /// minus R times its pitch change) over R dt, plus (right) or minus (left) the body's
  /// yaw rate times half-track over R. For a straight drive this is the command plus
  /// the pod's longitudinal slip over R. A lifted pod's wheels spin freely (any rate
  /// rolls without slip): its commanded rates.
  WheelRates no_slip_wheel_rates_radps = WheelRates::Zero();
};

/// The velocity of O in the level heading frame H (x forward along the heading, z up)
/// [m/s]: the frame the estimator gives its velocity in (`v_O_H_mps` is its x and z), so
/// that a truth can stand in for an estimate or score one.
[[nodiscard]] Eigen::Vector3d VelocityOfOInLevelHeading(const GroundTruth& truth);

enum class StepStatus { kOk, kInvalidInput };

class Simulator {
 public:
  /// Precomputes the wheel-centre paths. Precondition (ROVER_CHECK): positive radius,
  /// track and resolution (the config loaders reject such values from users).
  explicit Simulator(SimOptions options);

  /// Advances by dt_s (0 < dt_s <= 1) with the six wheel rates [rad/s] (clamped to the
  /// geometry's rate limit; non-finite rates count as 0). Produces one SensorFrame.
  /// Returns kInvalidInput (and does nothing) for a bad dt_s.
  StepStatus Step(const WheelRates& cmd, double dt_s);

  [[nodiscard]] const GroundTruth& Truth() const { return truth_; }
  [[nodiscard]] const hw::SensorFrame& LatestSensors() const { return frame_; }
  [[nodiscard]] const SimOptions& Options() const { return options_; }
  /// IMU k [body, front, rear] as built (its offsets and alignment: for scoring a
  /// calibration, never for the vehicle).
  [[nodiscard]] const ImuModel& Imu(std::size_t k) const { return imus_.at(k); }

  /// The simulator's own no-slip wheel rates for a forward path speed [m/s] and yaw rate
  /// [rad/s] from the current state (a test oracle, derived from the plant's constraint
  /// solve, not from the model): every in-contact pod's wheels roll exactly the path
  /// length that the mechanism travels when all pods aim for `speed_mps`; a lifted
  /// central pod's wheels spin at `speed_mps`, and a body carried by the end pods alone
  /// settles at the plant's sink speed with the end pods' wheels rolling apart to match.
  [[nodiscard]] WheelRates NoSlipWheelRates(double speed_mps, double yaw_rate_radps = 0.0,
                                            double dt_s = 0.005) const;

  /// Wheel-centre path height of the mean track (left/right) at course x [m].
  [[nodiscard]] double PathHeightAt(double x_m) const;

 private:
  using Vec8 = Eigen::Matrix<double, 8, 1>;
  struct PathPoint {
    Eigen::Vector2d p;        ///< (x, z)
    Eigen::Vector2d tangent;  ///< unit
  };
  struct Result {
    Vec8 u;
    bool central_contact = true;
  };

  /// A face of the wheel-centre path: where a wheel meets a riser at least R high.
  struct Face {
    double s_foot_m = 0.0;  ///< arc length where the path turns up the face
    double height_m = 0.0;  ///< the riser's height (the path's rise up to the top)
  };

  [[nodiscard]] PathPoint PathAt(double s) const;
  void FindFaces();
  /// Blocks (s_max_) each pod about to start up a face that eq. 11 on the pose u says it
  /// cannot climb; ds_max_m: the most a pod can advance in the coming substep.
  void UpdateClimbLimits(const Vec8& u, double ds_max_m);
  [[nodiscard]] double PathSAtX(double x_m) const;
  [[nodiscard]] double TrackHeightAt(const std::vector<double>& zc, double x_m) const;
  void Solve(Vec8& u, const std::array<double, 3>& s_target, bool central_contact, double theta_ref,
             double z_ref, double sink_weight, double pitch_weight) const;
  /// Path position minus R times the pod's world pitch: what the wheel angle measures
  /// (the wheel's rotation relative to its pod plus the pod's own pitch is what rolls).
  [[nodiscard]] double Rolled(const Vec8& u, int j) const;
  [[nodiscard]] double TravelError(const Vec8& u, const std::array<double, 3>& target,
                                   bool central_contact) const;
  [[nodiscard]] Result Advance(const Vec8& u0, const std::array<double, 3>& ds, double h, bool oracle) const;
  [[nodiscard]] Eigen::Vector2d AxleC(const Vec8& u, int j) const;
  void UpdateTruth(const Vec8& u, bool central_contact, double dt_s, const WheelRates& cmd,
                   const std::array<double, 3>& ds_cmd);
  void Sample(double dt_s, const WheelRates& cmd);
  void SampleEncoders(double dt_s, const WheelRates& cmd, std::normal_distribution<double>& n01);
  /// Each IMU's point in W: its frame's reference point plus its lever arm.
  [[nodiscard]] std::array<Eigen::Vector3d, 3> ImuPoints() const;
  [[nodiscard]] bool Dropped(SensorId id) const;

  SimOptions options_;
  // Sagittal vectors (x, z) of the geometry.
  Eigen::Vector2d p_OJ_[3];
  Eigen::Vector2d p_JC_[3];
  Eigen::Vector2d p_OC0_;
  // Wheel-centre paths sampled on a grid x_i = grid_x0_ + i * dx_.
  double grid_x0_ = 0.0;
  double dx_ = 0.002;
  std::vector<double> zc_left_, zc_right_, zc_mid_;
  std::vector<double> path_s_;  ///< cumulative arc length of the mean path at x_i
  std::vector<Face> faces_;     ///< in path order
  /// Each pod's path position may not pass this (the foot of a face it cannot climb).
  std::array<double, 3> s_max_{std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::infinity()};

  Vec8 u_ = Vec8::Zero();
  bool central_contact_ = true;
  double yaw_ = 0.0;
  double yaw_rate_ = 0.0;
  Eigen::Vector2d p_W_xy_ = Eigen::Vector2d::Zero();
  std::array<double, 6> wheel_angle_rad_{};
  std::array<double, 3> rolled_prev_{};

  GroundTruth truth_;
  hw::SensorFrame frame_;
  std::array<Eigen::Matrix3d, 3> R_prev_;
  std::mt19937 rng_;
  std::array<ImuModel, 3> imus_;
  std::array<double, 6> counted_angle_prev_rad_{};
  // The IMU points' previous positions and mean velocities (motion acceleration).
  std::array<Eigen::Vector3d, 3> p_imu_prev_;
  std::array<Eigen::Vector3d, 3> v_imu_prev_;
};

}  // namespace rover::sim
