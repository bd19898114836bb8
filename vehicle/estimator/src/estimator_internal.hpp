#pragma once
// What the estimator's sources share (internal): the model's rotations under short
// names, angle wrapping, the sensor-sample checks, the pods' wheel speeds, the level
// heading frame, and the gamma smoothing of both contact-angle designs. Inline, so that
// each update path keeps them in its own body.
#include <Eigen/Core>

#include <array>
#include <cmath>
#include "rover/common/units.hpp"
#include "rover/estimator/estimator.hpp"
#include "rover/model/spatial.hpp"

namespace rover::estimator {

// The model's rotations (rover/model/spatial.hpp), under the short names used here.
inline constexpr auto* Rx = &model::RotX;
inline constexpr auto* Ry = &model::RotY;

// Into [-pi, pi]. std::remainder(a, 2 pi) returns a itself for |a| <= pi (the quotient
// rounds to 0; at exactly 0.5 ties go to even, 0), so the fast path is bit-identical; it
// matters because libm's remainder would be a large share of the update's time
// (docs/BENCHMARKS.md "Estimator update"), and nearly every call here is already in
// range.
inline double Wrap(double a) { return (a >= -kPi && a <= kPi) ? a : std::remainder(a, 2.0 * kPi); }

inline bool Finite(const hw::ImuSample& s) { return s.gyro_radps.allFinite() && s.accel_mps2.allFinite(); }
// A sample the filters take: the driver calls it valid and its readings are finite.
inline bool Usable(const hw::ImuSample& s) { return s.valid && Finite(s); }

// Unit specific force of a plausible quasi-static accelerometer sample, or nothing.
inline bool UnitUp(const hw::ImuSample& s, double g, Eigen::Vector3d* u) {
  const double n = s.accel_mps2.norm();
  if (!(n > 0.5 * g && n < 1.5 * g)) return false;
  *u = s.accel_mps2 / n;
  return true;
}

// The rolling speed of each pod's wheels [central, front, rear], the mean of its right
// and left wheel (wheel order of rover/model/geometry.hpp) [m/s]; false when a rate is
// not finite.
inline bool PodWheelSpeeds(const hw::WheelEncoderSample& wheels, double wheel_radius_m,
                           std::array<double, 3>* s_mps) {
  const int wheel[3][2] = {{2, 3}, {0, 1}, {4, 5}};
  for (std::size_t j = 0; j < 3; ++j) {
    const double wr = wheels.rate_radps[static_cast<std::size_t>(wheel[j][0])];
    const double wl = wheels.rate_radps[static_cast<std::size_t>(wheel[j][1])];
    if (!std::isfinite(wr) || !std::isfinite(wl)) return false;
    (*s_mps)[j] = 0.5 * wheel_radius_m * (wr + wl);
  }
  return true;
}

// R_HB of the level heading frame H, from the unit "up" seen in B (the body's tilt).
inline Eigen::Matrix3d LevelHeadingRotation(const Eigen::Vector3d& up_B) {
  const double pitch = std::atan2(-up_B.x(), std::hypot(up_B.y(), up_B.z()));
  const double roll = std::atan2(up_B.y(), up_B.z());
  return Ry(pitch) * Rx(roll);
}

inline void Estimator::SmoothGamma(std::size_t j, double meas) {
  const double diff = Wrap(meas - gamma_[j]);
  gamma_[j] =
      std::abs(diff) > options_.gamma_jump_rad ? meas : Wrap(gamma_[j] + options_.gamma_smoothing * diff);
}

}  // namespace rover::estimator
