# rover::vehicle_core: the vehicle without DDS and without a simulator (docs/VEHICLE.md):
# the configuration, the control cycle, the fixed-rate loop with its command path and
# zero-wheel guard, the frame gate for real drivers' frames, and the plant registry
# (the plant contract itself is rover::hw). A public include folder only.
add_library(rover_vehicle_core
  src/config.cpp
  src/imu_config.cpp
  src/cycle.cpp
  src/frame_gate.cpp
  src/loop.cpp
  src/assistance.cpp)
add_library(rover::vehicle_core ALIAS rover_vehicle_core)
target_include_directories(rover_vehicle_core PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_vehicle_core
  PUBLIC rover::hw rover::control rover::model rover::estimator rover::assist rover::common
  PRIVATE rover::model_config rover::toml_config)
rover_target_warnings(rover_vehicle_core)

# The core's tests run it over the in-process simulator (rover::sim_plant): a test may
# link the simulator; rover-vehicle does not.
rover_cc_test(NAME vehicle_core_test
  SOURCES test/config_test.cpp test/cycle_test.cpp test/event_path_test.cpp test/loop_test.cpp
    test/frame_gate_test.cpp test/assistance_test.cpp
  LIBS rover::vehicle_core rover::sim_plant rover::status_testing)
if(TARGET vehicle_core_test)
  target_compile_definitions(vehicle_core_test PRIVATE ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
