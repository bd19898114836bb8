#pragma once
// The vehicle's plant from its configuration (docs/VEHICLE.md): the built-in simulator
// on a terrain course (`plant = "sim"`) or real drivers over DDS (`"dds"`), and the
// configuration source the cycle runs on (the estimator, or the simulator's truth).
#include <memory>
#include <string>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/hw/plant.hpp"
#include "rover/sim/simulator.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"

namespace rover::vehicle {

struct PlantSetup {
  std::unique_ptr<hw::Plant> plant;
  /// The simulator's ground truth (owned by the plant), nullptr with real drivers.
  const sim::GroundTruth* truth = nullptr;
  /// The course's left-track profile in the simulator's W (x from the start), for
  /// rt/rover/description; empty with real drivers.
  std::vector<double> terrain_x_m, terrain_z_m;
};

/// kNotFound / kParseError naming the course for a terrain that is neither built in nor
/// a readable terrain file (a configuration error); kUnavailable when the DDS plant's
/// endpoints cannot be created.
Result<PlantSetup> MakePlant(const VehicleConfig& config, dds::Participant& participant, const Clock& clock);

/// `estimator` "truth" (needs the simulator: kInvalidArgument otherwise) or "estimator".
Result<std::unique_ptr<ConfigurationSource>> MakeConfigurationSource(const VehicleConfig& config,
                                                                     const std::string& estimator,
                                                                     const sim::GroundTruth* truth);

/// The process's exit code for a failed factory: 2 for what the user configured
/// (a bad value, a missing or malformed file), 1 for a runtime failure.
int ExitCodeFor(const Status& status);

}  // namespace rover::vehicle
