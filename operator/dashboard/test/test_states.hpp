#pragma once
// Synthetic dashboard inputs shared by the tests, the sample tool and the benchmark.
#include "rover/dashboard/dashboard_input.hpp"

namespace rover::dashboard::testing {

/// MODEL.md default geometry, limits and a step course (0.30 m at x = 1.08 m).
DescriptionView DefaultDescription();

/// Rover at a step with the front pod pitched up onto the edge, driving; fills
/// history with 20 s of samples at 50 Hz (fixed-seed noise).
DashboardInput StepClimbInput(History& history);

/// Quaternion of a pure pitch about y (+ = nose down).
Quat PitchQuat(double pitch_rad);

}  // namespace rover::dashboard::testing
