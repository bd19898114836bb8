#pragma once
// Sagittal geometry shared by the memory and the predictor: x forward along the track,
// z up; a pitch is right-handed about y (+ nose down), as everywhere in the model.
#include <Eigen/Core>

#include <cmath>

namespace rover::assist {

/// The (x, z) components of p (a point of a body frame) seen in a frame pitched by
/// pitch_rad: Ry(pitch) p, y dropped.
[[nodiscard]] inline Eigen::Vector2d Pitched(double pitch_rad, const Eigen::Vector3d& p) {
  const double c = std::cos(pitch_rad);
  const double s = std::sin(pitch_rad);
  return {c * p.x() + s * p.z(), -s * p.x() + c * p.z()};
}

/// The pitch (+ nose down) of the direction d in the sagittal plane.
[[nodiscard]] inline double PitchOf(const Eigen::Vector2d& d) { return -std::atan2(d.y(), d.x()); }

[[nodiscard]] inline double WrapRad(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace rover::assist
