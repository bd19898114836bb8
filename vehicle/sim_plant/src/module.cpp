// The plant module rover_plant_sim: what rover-vehicle loads for `--plant sim`
// (rover/vehicle/plant_registry.hpp). Its one exported symbol registers the simulator.
#include "rover/sim_plant/register.hpp"

extern "C" __attribute__((visibility("default"))) void rover_register_plants(
    rover::vehicle::PlantRegistry& registry) {
  rover::sim_plant::RegisterSimPlant(registry);
}
