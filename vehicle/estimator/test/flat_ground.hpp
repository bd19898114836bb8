#pragma once
// The simulator on level ground, as the IMU calibration tests stand the rover on it:
// out-of-the-box IMUs, run `seed` and its own IMU units.
#include <cstdint>

#include "rover/sim/simulator.hpp"

namespace rover::estimator::testing {

inline constexpr double kDt = 0.005;  // the sensor rate (200 Hz)

inline sim::SimOptions Flat(std::uint32_t seed) {
  sim::SimOptions o;
  o.course = sim::BuiltinCourse("flat").value();
  o.seed = seed;
  o.imu_unit_seed = seed + 100;
  return o;
}

}  // namespace rover::estimator::testing
