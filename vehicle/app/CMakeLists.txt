# rover-vehicle: the vehicle process (docs/VEHICLE.md): the plant factory (the built-in
# DDS plant, plant modules), the DDS endpoints, the state publisher, real-time
# configuration, signals. It links no simulator: `--plant sim` loads the plant module
# rover_plant_sim (vehicle/sim_plant) at run time.
add_executable(rover_vehicle
  src/main.cpp
  src/calibrate.cpp
  src/convert.cpp
  src/prediction_convert.cpp
  src/dds_plant.cpp
  src/endpoints.cpp
  src/plant_factory.cpp
  src/realtime.cpp
  src/ros_outputs.cpp
  src/state_publisher.cpp)
set_target_properties(rover_vehicle PROPERTIES OUTPUT_NAME rover-vehicle
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
target_link_libraries(rover_vehicle PRIVATE rover::vehicle_core rover::dds rover::dds_cli rover::ros
  rover::hw_wire ${CMAKE_DL_LIBS})
rover_target_warnings(rover_vehicle)
# `--plant sim` needs the module next to the executable: build it with it.
add_dependencies(rover_vehicle rover_plant_sim)

# The IDL conversions at the vehicle's DDS edge (no DDS entities: CDR round trips).
rover_cc_test(NAME vehicle_convert_test
  SOURCES test/convert_test.cpp src/convert.cpp src/prediction_convert.cpp
  LIBS rover::vehicle_core rover::idl rover::ros)

# The DDS plant against a test's own drivers on a private domain: the frame gate's
# verdicts reach the diagnostics, nothing malformed reaches the estimator.
rover_cc_test(NAME vehicle_dds_plant_test
  SOURCES test/dds_plant_test.cpp src/dds_plant.cpp
  LIBS rover::vehicle_core rover::dds rover::hw_wire rover_test_support)

foreach(test vehicle_convert_test vehicle_dds_plant_test)
  if(TARGET ${test})
    target_include_directories(${test} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
  endif()
endforeach()

# rover-vehicle links no simulator: its link line has neither rover_sim nor
# rover_sim_plant (the plant module carries them), and it has none of their symbols.
if(ROVERLINK_BUILD_TESTS)
  add_test(NAME vehicle_links_no_simulator
    COMMAND ${CMAKE_COMMAND} -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
            -DBUILD_DIR=${CMAKE_BINARY_DIR} -DEXE=$<TARGET_FILE:rover_vehicle>
            -DLINK_FILE=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/rover_vehicle.dir/link.txt
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/links_no_simulator.cmake)
endif()

# The command line as a user meets it: --help, unknown or bad options, a bad or
# missing config file (exit 2 with a message naming the culprit), flags over the file.
if(ROVERLINK_BUILD_TESTS)
  foreach(mode help unknown_option bad_flag bad_config missing_config flag_overrides unknown_plant calibrate
               bad_calibration)
    add_test(NAME vehicle_cli_${mode}
      COMMAND $<TARGET_FILE:rover_with_fresh_domain>
              ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:rover_vehicle> -DMODE=${mode} -DDOMAIN=@DOMAIN@
              -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
  endforeach()
  set_tests_properties(vehicle_cli_flag_overrides vehicle_cli_calibrate PROPERTIES RESOURCE_LOCK rover_stack)
endif()
