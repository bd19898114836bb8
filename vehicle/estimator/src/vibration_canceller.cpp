#include "rover/estimator/vibration_canceller.hpp"

#include <algorithm>
#include <cmath>

#include "estimator_internal.hpp"

namespace rover::estimator {
namespace {

// The residual's running mean follows the mechanism's motion within about a vibration
// period; the canceller's fixed point is exact whatever it passes, since the mean is
// taken of the cleaned signal.
constexpr double kMeanTimeConstantS = 0.05;
constexpr double kFastestLearningS = 0.25;

// The wheels of each IMU's pod, in rover/model/geometry.hpp's order: the body IMU sits
// on the central pod.
constexpr std::array<std::array<std::size_t, 2>, 3> kPodWheels{{{2, 3}, {0, 1}, {4, 5}}};

}  // namespace

void VibrationCanceller::Filter(Channel* channel, double s, double c, double rate_radps, double dt_s,
                                double max_residual, Eigen::Vector3d* sample) const {
  const double r = std::abs(rate_radps);
  const Eigen::Vector3d cleaned = *sample - r * (s * channel->w_sin + c * channel->w_cos);
  *sample = cleaned;
  if (!channel->mean_valid) {
    channel->mean = cleaned;
    channel->mean_valid = true;
    return;
  }
  const Eigen::Vector3d residual = cleaned - channel->mean;
  channel->mean += std::min(1.0, dt_s / kMeanTimeConstantS) * residual;
  if (r < options_.learn_min_wheel_rate_radps || residual.cwiseAbs().maxCoeff() > max_residual) return;
  // Normalised LMS on the references r sin, r cos: sin^2 averages 1/2, so the gain 2 dt/tau
  // gives the amplitude's error a time constant tau. Until it has learned for tau, tau is
  // the time learned so far (an average of everything seen): it converges soon after
  // the first roll, and then holds against what is not vibration.
  channel->learned_s += dt_s;
  const double tau_s = std::clamp(channel->learned_s, kFastestLearningS, options_.learn_time_constant_s);
  const double gain = std::min(1.0, 2.0 * dt_s / tau_s) / r;
  channel->w_sin += gain * s * residual;
  channel->w_cos += gain * c * residual;
}

void VibrationCanceller::Cancel(hw::SensorFrame* frame) {
  if (options_.cycles_per_rev <= 0.0 || !frame->wheels.valid || frame->dt_s <= 0.0) return;
  hw::ImuSample* imus[3] = {&frame->body_imu, &frame->front_imu, &frame->rear_imu};
  for (std::size_t k = 0; k < 3; ++k) {
    hw::ImuSample& imu = *imus[k];
    if (!Usable(imu)) continue;
    const auto [right, left] = kPodWheels[k];
    const double angle_rad = 0.5 * (frame->wheels.angle_rad[right] + frame->wheels.angle_rad[left]);
    const double rate_radps = 0.5 * (frame->wheels.rate_radps[right] + frame->wheels.rate_radps[left]);
    if (!std::isfinite(angle_rad) || !std::isfinite(rate_radps)) continue;
    const double phase = options_.cycles_per_rev * angle_rad;
    const double s = std::sin(phase);
    const double c = std::cos(phase);
    Filter(&accel_[k], s, c, rate_radps, frame->dt_s, options_.learn_max_accel_mps2, &imu.accel_mps2);
    Filter(&gyro_[k], s, c, rate_radps, frame->dt_s, options_.learn_max_gyro_radps, &imu.gyro_radps);
  }
}

Eigen::Vector3d VibrationCanceller::AccelAmplitude(std::size_t k) const {
  const Channel& ch = accel_.at(k);
  return (ch.w_sin.array().square() + ch.w_cos.array().square()).sqrt().matrix();
}

Eigen::Vector3d VibrationCanceller::GyroAmplitude(std::size_t k) const {
  const Channel& ch = gyro_.at(k);
  return (ch.w_sin.array().square() + ch.w_cos.array().square()).sqrt().matrix();
}

}  // namespace rover::estimator
