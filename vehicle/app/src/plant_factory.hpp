#pragma once
// The vehicle's plant from its configuration (docs/VEHICLE.md "Plants"): the registry
// holds the built-in "dds" (real drivers); any other name is looked up as a plant module
// rover_plant_<name>.so (the simulator is "sim") in the plant path and registered from
// it. Also the configuration source the cycle runs on (the estimator, or the plant's
// truth where it has one).
#include <memory>
#include <string>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"
#include "rover/vehicle/plant_registry.hpp"

namespace rover::vehicle {

/// Where plant modules are looked for, in order: each directory of $ROVER_PLANT_PATH
/// (colon-separated), then lib/roverlink/plants next to the executable's bin/ folder
/// (the build tree and an installed tree alike).
std::vector<std::string> PlantModuleDirs();

/// The plant the configuration names. kNotFound naming the plant and the directories
/// searched for an unknown plant; kNotFound / kParseError naming the course for a
/// terrain that is neither built in nor a readable terrain file (a configuration
/// error); kUnavailable when a module cannot be loaded or a DDS endpoint not created.
Result<PlantSetup> MakePlant(const VehicleConfig& config, dds::Participant& participant, const Clock& clock);

/// `estimator` "truth" (takes the plant's truth source: kInvalidArgument for a plant
/// without one) or "estimator".
Result<std::unique_ptr<ConfigurationSource>> MakeConfigurationSource(const VehicleConfig& config,
                                                                     const std::string& estimator,
                                                                     PlantSetup* setup);

}  // namespace rover::vehicle
