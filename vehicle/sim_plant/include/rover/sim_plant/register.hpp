#pragma once
// The in-process simulator as the vehicle's plant "sim" (docs/VEHICLE.md "Plants"): the
// factory builds sim::SimPlant from the vehicle's [sim] configuration, with its truth as
// `--estimator truth`'s configuration source and a tap that publishes rt/rover/sim/truth.
// rover-vehicle loads it from the plant module rover_plant_sim (src/module.cpp); a test
// may register it directly.
#include "rover/vehicle/plant_registry.hpp"

namespace rover::sim_plant {

void RegisterSimPlant(vehicle::PlantRegistry& registry);

}  // namespace rover::sim_plant
