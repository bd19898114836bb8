#include "rover/sim/imu_model.hpp"

#include <algorithm>
#include <cmath>

namespace rover::sim {
namespace {

Eigen::Vector3d Draw3(double sigma, std::mt19937& rng, std::normal_distribution<double>& n01) {
  const Eigen::Vector3d v(n01(rng), n01(rng), n01(rng));
  return sigma * v;
}

// I + diag(scale errors) + off-diagonal cross-axis couplings: what the sensing element
// reports for a unit input along each axis.
Eigen::Matrix3d DrawGain(double scale_sigma, double cross_sigma, std::mt19937& rng,
                         std::normal_distribution<double>& n01) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  if (scale_sigma <= 0.0 && cross_sigma <= 0.0) return m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) += (r == c ? scale_sigma : cross_sigma) * n01(rng);
  }
  return m;
}

}  // namespace

ImuNoise ImuNoise::Calibrated() {
  ImuNoise n;
  n.gyro_unit_bias_sigma_radps = 0.0;
  n.gyro_scale_sigma = 0.0;
  n.gyro_cross_axis_sigma = 0.0;
  n.accel_unit_bias_sigma_mps2 = 0.0;
  n.accel_scale_sigma = 0.0;
  n.accel_cross_axis_sigma = 0.0;
  n.board_misalignment_sigma_rad = 0.0;
  n.vibration_mps2_per_radps = 0.0;
  n.vibration_radps_per_radps = 0.0;
  return n;
}

ImuModel::ImuModel(const ImuNoise& noise, const hw::ImuMounting& mounting, double time_offset_s, bool noisy,
                   std::mt19937& unit_rng, std::mt19937& run_rng)
    : noise_(noise), noisy_(noisy), time_offset_s_(std::max(0.0, time_offset_s)), R_FI_(mounting.R_FI()) {
  if (!noisy_) return;
  // The unit's own errors: a stream of their own, so that a run's noise never depends
  // on which unit is fitted, and a unit is the same unit in every run.
  std::normal_distribution<double> unit_n01(0.0, 1.0);
  const Eigen::Vector3d tilt = Draw3(noise_.board_misalignment_sigma_rad, unit_rng, unit_n01);
  if (tilt.norm() > 0.0) R_FI_ = R_FI_ * Eigen::AngleAxisd(tilt.norm(), tilt.normalized()).toRotationMatrix();
  gyro_unit_bias_ = Draw3(noise_.gyro_unit_bias_sigma_radps, unit_rng, unit_n01);
  accel_unit_bias_ = Draw3(noise_.accel_unit_bias_sigma_mps2, unit_rng, unit_n01);
  gyro_gain_ = DrawGain(noise_.gyro_scale_sigma, noise_.gyro_cross_axis_sigma, unit_rng, unit_n01);
  accel_gain_ = DrawGain(noise_.accel_scale_sigma, noise_.accel_cross_axis_sigma, unit_rng, unit_n01);
  // This power-up's offsets.
  std::normal_distribution<double> n01(0.0, 1.0);
  gyro_bias_ = Draw3(noise_.gyro_bias_sigma_radps, run_rng, n01);
  accel_bias_ = Draw3(noise_.accel_bias_sigma_mps2, run_rng, n01);
}

void ImuModel::Measure(const ImuTruth& truth, double dt_s, std::mt19937& run_rng,
                       std::normal_distribution<double>& n01, Eigen::Vector3d* gyro_I_radps,
                       Eigen::Vector3d* accel_I_mps2) {
  const double dt_noise = dt_s > 0.0 ? dt_s : 0.005;
  const double sg = noisy_ ? noise_.gyro_noise_density_radps_rthz / std::sqrt(dt_noise) : 0.0;
  const double sa = noisy_ ? noise_.accel_noise_density_mps2_rthz / std::sqrt(dt_noise) : 0.0;
  const double walk_g = noisy_ ? noise_.gyro_bias_walk_radps_rts * std::sqrt(dt_s) : 0.0;
  const double walk_a = noisy_ ? noise_.accel_bias_walk_mps2_rts * std::sqrt(dt_s) : 0.0;
  // Drawn only with a drift model (an option fixed per run), so that a run without
  // drift keeps the random sequence of the constant-bias model.
  if (walk_g > 0.0) gyro_bias_ += Draw3(walk_g, run_rng, n01);
  if (walk_a > 0.0) accel_bias_ += Draw3(walk_a, run_rng, n01);
  const Eigen::Vector3d ng = Draw3(sg, run_rng, n01);
  const Eigen::Vector3d na = Draw3(sa, run_rng, n01);

  Eigen::Vector3d w_F = truth.w_F_radps;
  Eigen::Vector3d f_F = truth.f_F_mps2;
  if (noisy_) {
    const double phase = noise_.vibration_cycles_per_rev * truth.wheel_angle_rad;
    const double rate = std::abs(truth.wheel_rate_radps);
    const double a_vib = noise_.vibration_mps2_per_radps * rate * std::sin(phase);
    const double w_vib = noise_.vibration_radps_per_radps * rate;
    f_F += Eigen::Vector3d(0.5 * a_vib, 0.0, a_vib);
    w_F += Eigen::Vector3d(w_vib * std::sin(phase + 1.0), w_vib * std::cos(phase), 0.0);
  }
  Eigen::Vector3d w_I = R_FI_.transpose() * w_F;
  Eigen::Vector3d f_I = R_FI_.transpose() * f_F;
  // Sampled time_offset_s before the frame's instant: the inputs interpolated back
  // toward the previous frame (offsets up to one frame; longer ones are clamped).
  if (have_prev_ && dt_s > 0.0 && time_offset_s_ > 0.0) {
    const double back = std::min(1.0, time_offset_s_ / dt_s);
    const Eigen::Vector3d w_now = w_I;
    const Eigen::Vector3d f_now = f_I;
    w_I += back * (w_prev_I_ - w_now);
    f_I += back * (f_prev_I_ - f_now);
    w_prev_I_ = w_now;
    f_prev_I_ = f_now;
  } else {
    w_prev_I_ = w_I;
    f_prev_I_ = f_I;
  }
  have_prev_ = true;
  *gyro_I_radps = gyro_gain_ * w_I + GyroBias() + ng;
  *accel_I_mps2 = accel_gain_ * f_I + AccelBias() + na;
}

}  // namespace rover::sim
