# rover::estimator: passive-joint Kalman filters and the contact-angle observer (pure).
add_library(rover_estimator
  src/estimator.cpp
  src/pod_filter.cpp
  src/axle_kinematics.cpp
  src/inertial_filter.cpp
  src/odometric_observer.cpp
  src/terrain_trace.cpp
  src/imu_calibration.cpp
  src/vibration_canceller.cpp
  src/calibration_procedure.cpp)
add_library(rover::estimator ALIAS rover_estimator)
target_include_directories(rover_estimator PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_estimator PUBLIC rover::hw rover::model_geometry Eigen3::Eigen)
rover_target_warnings(rover_estimator)
# Small fixed-size Eigen filters updated twice per control cycle: -O3 as for rover::model.
if(CMAKE_BUILD_TYPE MATCHES "Rel")
  target_compile_options(rover_estimator PRIVATE -O3)
endif()

rover_cc_test(NAME estimator_test
  SOURCES test/estimator_test.cpp test/imu_calibration_test.cpp test/calibration_procedure_test.cpp
    test/vibration_canceller_test.cpp
  LIBS rover::estimator rover::sim rover::model)

rover_cc_benchmark(NAME estimator_bench
  SOURCES bench/estimator_bench.cpp
  LIBS rover::estimator rover::sim)

# Closed loop with the kineto-static model and the vehicle's own control step
# (rover::vehicle_core's VehicleCycle, config/vehicle.toml): only this harness links them
# (the estimator library stays independent of both). It serves the closed-loop test and
# the estimator_sweep tool (its measurement aids: one run's time series, the start-phase
# and the degraded-mode sweeps).
if(ROVERLINK_BUILD_TESTS)
  add_library(rover_estimator_closed_loop STATIC test/support/closed_loop_harness.cpp)
  add_library(rover::estimator_closed_loop ALIAS rover_estimator_closed_loop)
  target_include_directories(rover_estimator_closed_loop PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/test/support")
  target_link_libraries(rover_estimator_closed_loop
    PUBLIC rover::estimator rover::vehicle_core
    PRIVATE rover::sim rover::model rover::control)
  rover_target_warnings(rover_estimator_closed_loop)

  add_executable(rover_estimator_sweep tool/estimator_sweep_main.cpp)
  target_link_libraries(rover_estimator_sweep PRIVATE rover::estimator_closed_loop rover::sim rover::cli_config
    CLI11::CLI11)
  set_target_properties(rover_estimator_sweep PROPERTIES OUTPUT_NAME estimator_sweep
    RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
  rover_target_warnings(rover_estimator_sweep)
  # The tool's command line: help, a usage error, and one short sweep that prints.
  add_test(NAME estimator_sweep_help COMMAND rover_estimator_sweep --help)
  add_test(NAME estimator_sweep_unknown_course COMMAND rover_estimator_sweep trace --course moon)
  set_tests_properties(estimator_sweep_unknown_course PROPERTIES WILL_FAIL TRUE)
  add_test(NAME estimator_sweep_start_sweep COMMAND rover_estimator_sweep start-sweep --phases 1
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(estimator_sweep_start_sweep PROPERTIES
    PASS_REGULAR_EXPRESSION "rest 0.01 s: worst gamma error [0-9.]+ deg")
endif()
rover_cc_test(NAME estimator_closed_loop_test
  SOURCES test/estimator_closed_loop_test.cpp
  LIBS rover::estimator_closed_loop)
if(TARGET estimator_closed_loop_test)
  target_compile_definitions(estimator_closed_loop_test PRIVATE ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Separate executable: it replaces the global operator new/delete to count allocations.
rover_cc_test(NAME estimator_alloc_test
  SOURCES test/alloc_test.cpp
  LIBS rover::estimator rover::sim rover::control rover::alloc_counter)
