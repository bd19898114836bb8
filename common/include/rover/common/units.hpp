#pragma once
// The one pi, and the degree/radian conversions. Header-only and dependency-free,
// so the pure libraries (model, sim, estimator) use it too (target rover::units).
// Angles are radians everywhere inside the code; degrees only at the edges (config
// files, displays), converted with these.
namespace rover {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

[[nodiscard]] constexpr double DegToRad(double deg) { return deg * kDegToRad; }
[[nodiscard]] constexpr double RadToDeg(double rad) { return rad * kRadToDeg; }

}  // namespace rover
