# rover-vehicle: the vehicle process.
#   rover::vehicle_core  config, the control cycle and the fixed-rate loop with its command
#                        path and zero-wheel guard (no DDS; the plant contract is rover::hw)
#   rover-vehicle        the executable: plant factory, DDS endpoints and plant, state
#                        publisher, real-time configuration, signals (docs/VEHICLE.md)
add_library(rover_vehicle_core
  src/config.cpp
  src/cycle.cpp
  src/loop.cpp)
add_library(rover::vehicle_core ALIAS rover_vehicle_core)
target_include_directories(rover_vehicle_core PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>")
target_link_libraries(rover_vehicle_core
  PUBLIC rover::hw rover::control rover::model rover::sim rover::estimator rover::common
  PRIVATE rover::model_config rover::toml_config)
rover_target_warnings(rover_vehicle_core)

add_executable(rover_vehicle
  src/main.cpp
  src/convert.cpp
  src/dds_plant.cpp
  src/endpoints.cpp
  src/plant_factory.cpp
  src/realtime.cpp
  src/ros_outputs.cpp
  src/state_publisher.cpp
  src/truth_publisher.cpp)
set_target_properties(rover_vehicle PROPERTIES OUTPUT_NAME rover-vehicle
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
target_link_libraries(rover_vehicle PRIVATE rover::vehicle_core rover::dds rover::dds_cli rover::ros rover::hw_wire)
rover_target_warnings(rover_vehicle)

rover_cc_test(NAME vehicle_core_test
  SOURCES test/config_test.cpp test/cycle_test.cpp test/event_path_test.cpp test/loop_test.cpp
  LIBS rover::vehicle_core)
if(TARGET vehicle_core_test)
  target_compile_definitions(vehicle_core_test PRIVATE ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The IDL conversions at the vehicle's DDS edge (no DDS entities: CDR round trips).
rover_cc_test(NAME vehicle_convert_test
  SOURCES test/convert_test.cpp src/convert.cpp
  LIBS rover::vehicle_core rover::idl)

# The command line as a user meets it: --help, unknown or bad options, a bad or
# missing config file (exit 2 with a message naming the culprit), flags over the file.
if(ROVERLINK_BUILD_TESTS)
  foreach(mode help unknown_option bad_flag bad_config missing_config flag_overrides)
    add_test(NAME vehicle_cli_${mode}
      COMMAND $<TARGET_FILE:rover_with_fresh_domain>
              ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:rover_vehicle> -DMODE=${mode} -DDOMAIN=@DOMAIN@
              -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
  endforeach()
  set_tests_properties(vehicle_cli_flag_overrides PROPERTIES RESOURCE_LOCK rover_stack)
endif()
