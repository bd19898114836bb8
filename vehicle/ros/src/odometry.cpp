#include "rover/ros/odometry.hpp"

#include <cmath>

namespace rover::ros {
namespace {
Eigen::Quaterniond Exp(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation_vector / angle));
}

// The fused velocity is one instant's, the wheels' increments the mean over the whole
// interval: over an interval far longer than a state period (50 Hz), a driver or the
// vehicle stalled, and the rover may have braked or started meanwhile, so the wheels
// carry the position across it.
constexpr double kMaxFusedIntervalS = 0.1;
}  // namespace

void DeadReckoning::Update(const OdometryInput& in) {
  if (!std::isfinite(in.dt_s) || in.dt_s <= 0.0 || !in.V_WB_B.coeffs().allFinite()) return;
  const double dt = in.dt_s;
  // Wheels cannot measure lateral velocity or roll rate (the rover cannot move that way
  // without slip): the forward model's values there are estimate noise (the roll
  // estimates tilt its controllable subspace a little), so they are held at zero,
  // as wheel odometry does for a differential drive.
  Eigen::Vector3d w = in.V_WB_B.angular();
  Eigen::Vector3d v = in.V_WB_B.linear();
  w.x() = 0.0;
  v.y() = 0.0;
  // The translation is taken at the interval's mid rotation: exact for a constant
  // twist on a circle to second order.
  Eigen::Vector3d dp;
  if (in.tilt_valid && std::isfinite(in.body_pitch_rad) && std::isfinite(in.body_roll_rad)) {
    // The estimator's tilt holds where integrating the wheels' pitch rate drifts (a
    // slipping pod, a riser contact).
    const Eigen::Quaterniond q_tilt = Eigen::AngleAxisd(in.body_pitch_rad, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(in.body_roll_rad, Eigen::Vector3d::UnitX());
    // The wheels give the heading's rate, free of a gyro's bias; where the gyro disagrees
    // (a pod changing slope turns the six-wheel least squares on a straight path; a
    // skid) the gyro does.
    double yaw_rate_radps = (q_tilt * w).z();
    if (in.gyro_valid) {
      const double gyro_yaw_rate_radps = (q_tilt * in.gyro_radps).z();
      if (std::abs(gyro_yaw_rate_radps - yaw_rate_radps) > noise_.heading_gyro_disagreement_radps) {
        yaw_rate_radps = gyro_yaw_rate_radps;
      }
    }
    const double yaw_mid = yaw_rad_ + 0.5 * dt * yaw_rate_radps;
    // The path: the estimator's fused velocity of O where it has one. The forward
    // model's least squares over six wheels is thrown off while a pod changes slope
    // (a ramp's foot: the odometry then sank where the rover climbed); the fusion
    // follows the wheels that roll and the IMUs.
    const bool fused = in.velocity_valid && std::isfinite(in.v_O_H_mps[0]) && std::isfinite(in.v_O_H_mps[1]);
    const Eigen::Vector3d v_H = fused ? Eigen::Vector3d(in.v_O_H_mps[0], 0.0, in.v_O_H_mps[1]) : q_tilt * v;
    dp = Eigen::AngleAxisd(yaw_mid, Eigen::Vector3d::UnitZ()) * (v_H * dt);
    yaw_rad_ += dt * yaw_rate_radps;
    q_ = (Eigen::AngleAxisd(yaw_rad_, Eigen::Vector3d::UnitZ()) * q_tilt).normalized();
  } else {
    const Eigen::Quaterniond q_mid = q_ * Exp(0.5 * dt * w);
    dp = q_mid * (v * dt);
    q_ = (q_ * Exp(dt * w)).normalized();
    const Eigen::Vector3d x_W = q_ * Eigen::Vector3d::UnitX();
    yaw_rad_ = std::atan2(x_W.y(), x_W.x());
  }
  p_ += dp;
  const double ds = dp.norm();
  distance_m_ += ds;
  twist_ = model::Twist(w, v);
  slip_ = std::isfinite(in.slip_residual_mps) ? in.slip_residual_mps : 0.0;
  gamma_var_ = std::isfinite(in.gamma_variance_rad2) ? std::max(0.0, in.gamma_variance_rad2) : 0.0;

  // Variance growth (random walks): with distance, with slip over time, and with the
  // contact angle's uncertainty, which tilts the forward model's velocity by gamma's
  // error (a position error of ds * sigma_gamma per step, mostly vertical).
  const double slip_var = noise_.slip_time_s * slip_ * slip_ * dt;
  const double q_xy = noise_.distance_m2_per_m * ds + slip_var + gamma_var_ * ds * ds;
  const double q_z = q_xy + gamma_var_ * ds * ds;
  const double turn = std::abs(w.z()) * dt;
  const double q_yaw = noise_.heading_rad2_per_rad * turn + noise_.heading_rad2_per_m * ds +
                       slip_var / (noise_.slip_yaw_lever_m * noise_.slip_yaw_lever_m);
  pose_var_(0) += q_xy;
  pose_var_(1) += q_xy;
  pose_var_(2) += q_z;
  pose_var_(3) += noise_.heading_rad2_per_m * ds;
  pose_var_(4) += noise_.heading_rad2_per_m * ds + gamma_var_ * ds;
  pose_var_(5) += q_yaw;
}

void WheelOdometry::Update(const Sample& sample) {
  if (sample.wheel_stamp_s < 0.0) return;
  if (has_previous_ && sample.wheel_stamp_s <= previous_stamp_s_) return;
  if (has_previous_) {
    const double dt = sample.wheel_stamp_s - previous_stamp_s_;
    model::WheelRates mean_rates;
    bool turned = false;
    for (std::size_t i = 0; i < model::kNumWheels; ++i) {
      const double increment_rad = sample.wheel_angle_rad[i] - previous_angle_rad_[i];
      mean_rates[static_cast<Eigen::Index>(i)] = increment_rad / dt;
      turned = turned || increment_rad != 0.0;
    }
    const model::ForwardResult fwd =
        model::ForwardVelocity(geometry_, sample.configuration, mean_rates, model::MeasuredRatesOptions());
    OdometryInput in;
    in.V_WB_B = fwd.V_WB_B;
    in.dt_s = dt;
    in.slip_residual_mps = fwd.residual_norm;
    in.gamma_variance_rad2 = sample.gamma_sigma_max_rad * sample.gamma_sigma_max_rad;
    in.tilt_valid = sample.tilt_valid;
    in.body_pitch_rad = sample.body_pitch_rad;
    in.body_roll_rad = sample.body_roll_rad;
    // No encoder count in the interval: the rover stands (a zero-velocity update), and the
    // fused velocity's noise must not move a parked rover.
    in.velocity_valid = sample.velocity_valid && turned && dt <= kMaxFusedIntervalS;
    in.v_O_H_mps = sample.v_O_H_mps;
    in.gyro_valid = sample.gyro_valid;
    in.gyro_radps = sample.gyro_radps;
    dead_reckoning_.Update(in);
  }
  previous_angle_rad_ = sample.wheel_angle_rad;
  previous_stamp_s_ = sample.wheel_stamp_s;
  has_previous_ = true;
}

Eigen::Matrix<double, 6, 6> DeadReckoning::PoseCovariance() const { return pose_var_.asDiagonal(); }

Eigen::Matrix<double, 6, 6> DeadReckoning::TwistCovariance() const {
  const double lin = noise_.twist_base_mps * noise_.twist_base_mps + slip_ * slip_ +
                     gamma_var_ * twist_.linear().squaredNorm();
  const double ang = noise_.twist_base_radps * noise_.twist_base_radps + slip_ * slip_;
  Eigen::Matrix<double, 6, 1> var;
  var << lin, lin, lin, noise_.unobservable_variance, ang, ang;
  return var.asDiagonal();
}

}  // namespace rover::ros
