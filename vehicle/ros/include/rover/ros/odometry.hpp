#pragma once
// Dead reckoning for rt/odom: the heading from the forward model's yaw rate, the path from
// the estimator's fused velocity of O (the forward model's twist without one), with
// a covariance that grows with distance, turning, slip and the contact-angle
// uncertainty (docs/ROS2.md gives the model and its constants). Pure.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

#include "rover/model/geometry.hpp"
#include "rover/model/model.hpp"
#include "rover/model/spatial.hpp"

namespace rover::ros {

/// Growth of the odometry covariance (docs/ROS2.md). Variances are in odom axes.
struct OdometryNoise {
  double distance_m2_per_m = 1e-4;     ///< position variance per metre travelled
  double heading_rad2_per_rad = 1e-3;  ///< yaw variance per radian turned
  double heading_rad2_per_m = 1e-4;    ///< yaw variance per metre travelled
  double slip_time_s = 1.0;            ///< slip (residual [m/s]) acts as a random walk over this
  double slip_yaw_lever_m = 0.3;       ///< slip turns the heading over this lever (half track)
  double twist_base_mps = 0.01;        ///< std of a measured linear rate without slip
  double twist_base_radps = 0.01;      ///< std of a measured angular rate without slip
  double unobservable_variance = 1e3;  ///< roll rate: not measured by the wheels
  /// Yaw-rate disagreement [rad/s] between the wheels (forward model) and the body gyro
  /// above which the heading follows the gyro: a pod changing slope or slipping makes
  /// the six-wheel least squares turn the rover; below it the wheels, free of the
  /// gyro's bias, are kept.
  double heading_gyro_disagreement_radps = 0.01;
};

struct OdometryInput {
  model::Twist V_WB_B;  ///< mean body twist over dt (forward model) [rad/s, m/s]
  double dt_s = 0.0;
  double slip_residual_mps = 0.0;    ///< forward-model residual norm
  double gamma_variance_rad2 = 0.0;  ///< largest contact-angle variance of the pods
  /// The body's pitch and roll [rad] from the estimator (its IMU's gravity direction),
  /// when tilt_valid: the pose takes them as they are (R = Rz(yaw) Ry(pitch) Rx(roll))
  /// and only the heading is integrated. Otherwise the whole rotation is integrated.
  bool tilt_valid = false;
  double body_pitch_rad = 0.0;
  double body_roll_rad = 0.0;
  /// With tilt_valid: O's velocity (forward, up) in the level heading frame, fused by
  /// the estimator from the wheels and the IMUs [m/s], when velocity_valid; then the
  /// position follows it and the forward model gives only the heading.
  bool velocity_valid = false;
  std::array<double, 2> v_O_H_mps{};
  /// The body gyro [rad/s] in B (gyro_valid): the heading's rate where the wheels' one
  /// disagrees with it (OdometryNoise::heading_gyro_disagreement_radps).
  bool gyro_valid = false;
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();
};

class DeadReckoning {
 public:
  explicit DeadReckoning(OdometryNoise noise = {}) : noise_(noise) {}

  /// Integrates one interval (midpoint rule on the rotation). Ignores a non-finite or
  /// non-positive dt and non-finite twists (the pose keeps its last value).
  void Update(const OdometryInput& in);

  [[nodiscard]] const Eigen::Vector3d& position_m() const { return p_; }
  [[nodiscard]] const Eigen::Quaterniond& orientation() const { return q_; }
  /// The heading it integrates (about W's z) [rad].
  [[nodiscard]] double yaw_rad() const { return yaw_rad_; }
  [[nodiscard]] double distance_m() const { return distance_m_; }
  /// Row-major 6x6 over (x, y, z, rot x, rot y, rot z), as nav_msgs/Odometry.
  [[nodiscard]] Eigen::Matrix<double, 6, 6> PoseCovariance() const;
  /// The twist's covariance for the last interval, in base_link (x, y, z, rot x, y, z).
  [[nodiscard]] Eigen::Matrix<double, 6, 6> TwistCovariance() const;
  [[nodiscard]] const model::Twist& last_twist() const { return twist_; }

 private:
  OdometryNoise noise_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  double yaw_rad_ = 0.0;  ///< heading, integrated about W's z (with an estimated tilt)
  double distance_m_ = 0.0;
  Eigen::Matrix<double, 6, 1> pose_var_ = Eigen::Matrix<double, 6, 1>::Zero();
  model::Twist twist_;
  double slip_ = 0.0;
  double gamma_var_ = 0.0;
};

/// Dead reckoning from the wheel encoders: the wheel-angle increments between two
/// samples give the mean wheel rates over the interval, and the forward model on the
/// configuration estimate gives the mean twist, whatever the samples' timing (the model
/// is linear in the wheel rates). The one odometry of the vehicle: rt/rover/state's pose,
/// rt/odom and TF all read it.
class WheelOdometry {
 public:
  explicit WheelOdometry(model::Geometry geometry, OdometryNoise noise = {})
      : geometry_(std::move(geometry)), dead_reckoning_(noise) {}

  struct Sample {
    std::array<double, model::kNumWheels> wheel_angle_rad{};  ///< accumulated encoder angles
    double wheel_stamp_s = -1.0;                              ///< their sample time (< 0: none)
    model::Configuration configuration;                       ///< the estimate's
    double gamma_sigma_max_rad = 0.0;                         ///< largest contact-angle 1-sigma
    bool tilt_valid = false;                                  ///< the estimator's body tilt
    double body_pitch_rad = 0.0;
    double body_roll_rad = 0.0;
    bool gyro_valid = false;                               ///< the newest body gyro sample
    Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  ///< in B [rad/s]
    bool velocity_valid = false;                           ///< the estimator's fused velocity of O
    std::array<double, 2> v_O_H_mps{};                     ///< (forward, up) in the level heading frame
  };

  /// Integrates from the previous sample to this one; a sample that is not newer than
  /// the previous one changes nothing.
  void Update(const Sample& sample);
  [[nodiscard]] const DeadReckoning& dead_reckoning() const { return dead_reckoning_; }

 private:
  model::Geometry geometry_;
  DeadReckoning dead_reckoning_;
  bool has_previous_ = false;
  std::array<double, model::kNumWheels> previous_angle_rad_{};
  double previous_stamp_s_ = 0.0;
};

}  // namespace rover::ros
