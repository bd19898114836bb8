# rover::sim_plant: the in-process simulator as the vehicle's plant "sim" (docs/VEHICLE.md
# "Plants"): sim::SimPlant from the vehicle's [sim] configuration, its truth as a
# configuration source (`--estimator truth`) and the tap that publishes
# rt/rover/sim/truth. rover_plant_sim is the same as a plant module that rover-vehicle
# loads at run time, so that the vehicle's own binary does not contain the simulator.
add_library(rover_sim_plant
  src/register.cpp
  src/truth_source.cpp
  src/truth_tap.cpp)
add_library(rover::sim_plant ALIAS rover_sim_plant)
target_include_directories(rover_sim_plant PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_sim_plant PUBLIC rover::sim rover::sim_wire rover::vehicle_core rover::dds rover::idl)
rover_target_warnings(rover_sim_plant)

# The module: one exported symbol (rover_register_plants); everything else it links
# stays inside it (hidden, and the static libraries' symbols not exported), so that
# nothing it contains can interpose on the vehicle's own copy.
add_library(rover_plant_sim MODULE src/module.cpp)
target_link_libraries(rover_plant_sim PRIVATE rover::sim_plant)
set_target_properties(rover_plant_sim PROPERTIES
  PREFIX ""
  OUTPUT_NAME rover_plant_sim
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib/roverlink/plants")
target_link_options(rover_plant_sim PRIVATE "LINKER:--exclude-libs,ALL")
rover_target_warnings(rover_plant_sim)
