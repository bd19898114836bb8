# rover-sim: the simulator as its own process behind the driver contract (docs/SIM.md).
# A thin main, its configuration (config/sim.toml) and SimDriver, which wires the
# simulator, the motors and the faults to the DDS topics of real drivers.
add_executable(rover_sim_app
  main.cpp
  sim_config.cpp
  sim_driver.cpp)
set_target_properties(rover_sim_app PROPERTIES OUTPUT_NAME rover-sim
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
target_link_libraries(rover_sim_app PRIVATE rover::sim rover::sim_wire rover::hw_wire rover::model_config
  rover::dds rover::dds_cli rover::toml_config)
rover_target_warnings(rover_sim_app)

if(ROVERLINK_BUILD_TESTS)
  # The command line (test/cli_test.cmake): help, usage and configuration errors -> 2.
  foreach(mode help unknown_option bad_flag bad_course bad_config missing_config runs)
    add_test(NAME sim_cli_${mode}
      COMMAND $<TARGET_FILE:rover_with_fresh_domain>
              ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:rover_sim_app> -DMODE=${mode} -DDOMAIN=@DOMAIN@
              -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
  endforeach()
  set_tests_properties(sim_cli_runs PROPERTIES RESOURCE_LOCK rover_stack)
endif()
