#pragma once
// Synthetic dashboard inputs shared by the tests, the sample tool and the benchmark.
#include <string>
#include <vector>

#include "rover/dashboard/dashboard_input.hpp"

namespace rover::dashboard::testing {

/// MODEL.md default geometry, limits and a step course (0.30 m at x = 1.08 m).
DescriptionView DefaultDescription();

/// The prediction of the step-climb sample: the central pod meets the 0.30 m step
/// 0.45 m ahead and the rear pod 1.00 m ahead; the path is traced 0.60 m ahead of
/// the central axle. critical: the stability falls to 0.18 at 1.00 m and the rear
/// pod's climb margin is 0.80 (not climbable), with a critical warning; otherwise
/// the least stability is 0.62 and the warning announces the central pod's riser.
PredictionView StepPrediction(bool critical);

/// Rover at a step with the front pod pitched up onto the edge, driving; fills
/// history with 20 s of samples at 50 Hz (fixed-seed noise).
DashboardInput StepClimbInput(History& history);

/// One panel configuration the dashboard shows in use.
struct NamedInput {
  std::string name;
  DashboardInput input;
};

/// Every configuration the tests render: the step-climb sample, no data at
/// all, the uncertain estimate (degraded badge, a slipping pod, wide bands),
/// all pods slipping, e-stop with a singular configuration, a stale link, no
/// description (default geometry, no terrain), NaN fields across the panels,
/// lost contact, stopped with no command ever received, a critical prediction
/// (low stability, a riser the rear pod cannot climb), a prediction the vehicle
/// could not make, a stale prediction. history backs the
/// inputs that have a timeline.
std::vector<NamedInput> AllConfigurations(History& history);

/// Quaternion of a pure pitch about y (+ = nose down).
Quat PitchQuat(double pitch_rad);

}  // namespace rover::dashboard::testing
