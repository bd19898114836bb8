// Passive-joint Kalman filters and the contact-angle observer: see the header. This file
// holds the update's order (the body tilt, the joint filters, the contact angles, the
// output); the sub-filters are in their own sources: the joint filters of the end pods
// (pod_filter.cpp), the axle kinematics of both contact-angle designs
// (axle_kinematics.cpp), the inertial filter (inertial_filter.cpp), the odometric
// observer (odometric_observer.cpp) and the terrain trace (terrain_trace.cpp).
#include "rover/estimator/estimator.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <utility>
#include "estimator_internal.hpp"

namespace rover::estimator {

Estimator::Estimator(EstimatorOptions options) : options_(std::move(options)), trace_(options_) { Reset(); }

void Estimator::Reset() {
  for (PodFilter& f : pods_) f = PodFilter{};
  g_B_ = Eigen::Vector3d::UnitZ();
  u_B_raw_ = Eigen::Vector3d::UnitZ();
  raw_body_ok_ = false;
  w_P_prev_ok_ = {false, false, false};
  f_prev_ok_ = {false, false, false};
  f_change_mps2_ = {0.0, 0.0, 0.0};
  imu_age_fraction_ = 0.0;
  a_C_ok_ = {false, false, false};
  ForgetAxleVelocities();
  v_C_unfelt_ = {0, 0, 0};
  pod_gyro_ok_ = {false, false, false};
  body_tilt_init_ = false;
  v_O_H_.setZero();
  v_init_ = false;
  v_I_.setZero();
  xi_.setZero();
  Pi_.setIdentity();
  g_I_ = Eigen::Vector3d::UnitZ();
  acc_lp_.setZero();
  inertial_init_ = false;
  inertial_lost_s_ = 0.0;
  inertial_gap_ = false;
  slip_ = {0.0, 0.0, 0.0};
  slipping_ = {false, false, false};
  gamma_sigma_ = {0.5, 0.5, 0.5};
  common_var_m2ps2_ = 0.0;
  gamma_sigma_init_ = false;
  gamma_ = {0.0, 0.0, 0.0};
  eps_ = {0.0, 0.0, 0.0};
  central_contact_ = true;
  ResetTrace();
  out_ = EstimatorOutput{};
}

// How much each IMU's specific force changed since the last frame, and how far apart
// this frame's IMUs sampled (their oldest age: the aligner moved the others to it).
void Estimator::NoteSpecificForceChanges(const hw::SensorFrame& frame, double dt) {
  const hw::ImuSample* imus[3] = {&frame.body_imu, &frame.front_imu, &frame.rear_imu};
  double oldest_s = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const hw::ImuSample& s = *imus[k];
    const bool ok = Usable(s);
    f_change_mps2_[k] = ok && f_prev_ok_[k] ? (s.accel_mps2 - f_prev_[k]).norm() : 0.0;
    if (ok) {
      f_prev_[k] = s.accel_mps2;
      if (std::isfinite(s.sample_age_s)) oldest_s = std::max(oldest_s, s.sample_age_s);
    }
    f_prev_ok_[k] = ok;
  }
  imu_age_fraction_ = dt > 0.0 ? std::clamp(oldest_s / dt, 0.0, 1.0) : 0.0;
}

const EstimatorOutput& Estimator::Update(const hw::SensorFrame& frame) {
  const double g = options_.geometry.gravity_mps2;
  double dt = frame.dt_s;
  if (!(dt > 0.0 && dt < 0.5)) dt = 0.0;
  NoteSpecificForceChanges(frame, dt);
  Eigen::Vector3d u_B;
  const bool body_ok = Usable(frame.body_imu) && UnitUp(frame.body_imu, g, &u_B);
  raw_body_ok_ = body_ok;
  body_gyro_ok_ = Usable(frame.body_imu);
  if (body_gyro_ok_) w_B_ = frame.body_imu.gyro_radps;
  if (body_ok) {
    u_B_raw_ = u_B;
    raw_body_norm_ = frame.body_imu.accel_mps2.norm();
    w_B_ = frame.body_imu.gyro_radps;
    if (!body_tilt_init_) {
      g_B_ = u_B;
      body_tilt_init_ = true;
    } else {
      // Complementary filter: the world's "up" seen from B turns by -w_B. With the
      // motion model the accelerometer's gain falls off with the magnitude's departure
      // from g (an impact, a vertical acceleration), so that those samples barely tilt
      // the estimate; a horizontal acceleration leaves the magnitude near g and is
      // averaged out by the filter's time constant (0.25 s).
      double k = options_.body_tilt_gain;
      if (options_.tilt_motion_model) {
        const double dev = (raw_body_norm_ - g) / (0.05 * g);
        k /= 1.0 + dev * dev;
      }
      g_B_ -= dt * w_B_.cross(g_B_);
      g_B_ = ((1.0 - k) * g_B_.normalized() + k * u_B).normalized();
    }
  }
  for (int j = 1; j <= 2; ++j) UpdatePod(j, frame, dt, body_ok && body_tilt_init_, g_B_);
  if (options_.inertial_velocity && options_.tilt_motion_model) {
    UpdateGammaInertial(frame, dt);
  } else {
    UpdateGamma(frame, body_ok);
  }
  Publish(frame.stamp_s);
  return out_;
}

void Estimator::Publish(double stamp_s) {
  out_.stamp_s = stamp_s;
  out_.initialized = pods_[1].initialized && pods_[2].initialized;
  out_.body_pitch_rad = std::atan2(-g_B_.x(), std::hypot(g_B_.y(), g_B_.z()));
  out_.body_roll_rad = std::atan2(g_B_.y(), g_B_.z());
  for (int j = 1; j <= 2; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const PodFilter& f = pods_[jj];
    PodEstimate& e = out_.pod(j);
    e.alpha_rad = f.x(0);
    e.beta_rad = f.x(1);
    e.alpha_rate_radps = f.x(2);
    e.beta_rate_radps = f.x(3);
    e.gamma_rad = gamma_[jj];
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(e.covariance.data()) = f.P;
    e.in_contact = true;  // the plant keeps end pods down; no force sensing to say otherwise
    e.imu_valid = imu_ok_[jj];
    model::EndPodAngles& c = out_.configuration.end_pod(j);
    c.alpha_rad = e.alpha_rad;
    c.beta_rad = e.beta_rad;
    c.gamma_rad = e.gamma_rad;
  }
  out_.gamma0_rad = gamma_[0];
  out_.central_in_contact = central_contact_;
  out_.v_O_H_mps = {v_O_H_.x(), v_O_H_.y()};
  out_.v_inertial_H_mps = {v_I_.x(), v_I_.y()};
  out_.slip_mps = slip_;
  out_.slipping = slipping_;
  out_.gamma_sigma_rad = gamma_sigma_;
  out_.trace_anchored = trace_anchored_;
  out_.configuration.gamma0_rad = gamma_[0];
}

}  // namespace rover::estimator
