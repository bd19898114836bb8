# Multi-process integration tests: the real executables as separate processes on
# a private DDS domain each (rover_stack_test, cmake/RoverTesting.cmake: label
# integration, RESOURCE_LOCK rover_stack so that two of them never share the two cores).
add_executable(rover_test_commander test_commander.cpp)
target_link_libraries(rover_test_commander PRIVATE rover::dds rover::dds_cli)
set_target_properties(rover_test_commander PROPERTIES OUTPUT_NAME test_commander
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_test_commander)

add_executable(rover_state_probe state_probe.cpp)
target_link_libraries(rover_state_probe PRIVATE rover::dds rover::dds_cli)
set_target_properties(rover_state_probe PROPERTIES OUTPUT_NAME state_probe
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_state_probe)

rover_stack_test(NAME vehicle_failsafe_test
  SOURCES vehicle_failsafe_test.cpp
  LIBS rover::dds rover::test_support
  TIMEOUT 180
  USES rover_test_commander)

rover_stack_test(NAME log_level_test
  SOURCES log_level_test.cpp
  LIBS rover::dds rover::test_support
  TIMEOUT 120)

rover_stack_test(NAME scenarios_test
  SOURCES scenarios_test.cpp
  LIBS rover::dds rover::test_support
  TIMEOUT 240
  USES rover_test_commander rover_state_probe)

# Discovery through `fastdds discovery` (docs/DEPLOYMENT.md): on loopback, and on hosts
# made of network namespaces (root; skipped without): two vehicle hosts and a recorder
# host through a server host, a wrong server address, the server restarted.
rover_stack_test(NAME discovery_server_test
  SOURCES discovery_server_test.cpp
  LIBS rover::dds rover::mcap rover::test_support
  TIMEOUT 180
  USES rover_bridge rover_test_commander rover_keystore)

# Teleop over an emulated radio link (docs/DEPLOYMENT.md "Teleop over a radio link";
# root and NFQUEUE, skipped without): the step mission with dashboard frames on, and a cut.
# Label slow: timing through a userspace delay, left out of the sanitizer stage.
rover_stack_test(NAME teleop_link_test
  SOURCES teleop_link_test.cpp
  LIBS rover::teleop_run rover::test_support
  TIMEOUT 300
  LABEL slow
  USES rover_operator rover_bridge)

rover_stack_test(NAME stack_scenarios_test
  SOURCES stack_scenarios_test.cpp
  LIBS rover::dds rover::mcap rover::test_support rover::live_run nlohmann_json::nlohmann_json
  TIMEOUT 300
  USES rover_operator rover_bridge)

# rover-bridge on the running vehicle: split files each with the latched description;
# the ros2 profile decoded by Foxglove's ROS 2 decoders (tests/interop/mcap_reader/read_ros2.mjs);
# a snapshot around an operator mission's e-stop.
rover_stack_test(NAME bridge_recording_test
  SOURCES bridge_recording_test.cpp
  LIBS rover::dds rover::mcap rover::test_support nlohmann_json::nlohmann_json
  TIMEOUT 300
  USES rover_operator rover_bridge)

# ROS 2 standard outputs and TwistStamped (docs/ROS2.md); decodes the recordings with
# tests/interop/mcap_reader/read_ros2_std.mjs and read_ros2.mjs (Node); the whole
# stack's ros2-profile recording and its playback onto the standard DDS types.
rover_stack_test(NAME ros2_outputs_test
  SOURCES ros2_outputs_test.cpp
  LIBS rover::dds rover::model rover::test_support rover::live_run nlohmann_json::nlohmann_json
  TIMEOUT 300
  USES rover_bridge rover_test_commander rover_operator)

# The event-driven command path on the real process with the DDS plant: a 1 kHz burst.
rover_stack_test(NAME event_path_integration_test
  SOURCES event_path_test.cpp
  LIBS rover::dds rover::test_support
  TIMEOUT 120)

# rt/rover/sim/truth: the recorded gamma error (state joined with truth)
# against the vehicle's in-process figure; absent with --plant dds.
rover_stack_test(NAME sim_truth_test
  SOURCES sim_truth_test.cpp
  LIBS rover::dds rover::mcap rover::sim rover::test_support
  TIMEOUT 180
  USES rover_bridge rover_test_commander)

# rover-sim behind the driver contract (docs/SIM.md), this test as the vehicle: frame
# rate, seq and stamps, truth per frame, the terrain, the motors' lag, another vehicle's
# setpoints ignored, the drivers' own watchdog. Needs rover-sim only, not the vehicle.
rover_cc_test(NAME rover_sim_test
  SOURCES rover_sim_test.cpp
  LIBS rover::dds rover::test_support
  LABELS integration TIMEOUT 120 RESOURCE_LOCK rover_stack)
if(TARGET rover_sim_test)
  target_compile_definitions(rover_sim_test PRIVATE ROVER_SIM_BIN="$<TARGET_FILE:rover_sim_app>")
  add_dependencies(rover_sim_test rover_sim_app)
endif()

# Each of rover-sim's faults, a driver that dies and one for another vehicle: the
# vehicle's reaction read from the recorded plant interface and its diagnostics. Eight
# live runs of four processes: slow, so the sanitizer stage leaves them out (the frame
# gate and the DDS plant run instrumented in vehicle_core_test and vehicle_dds_plant_test,
# rover-sim in rover_sim_test).
rover_stack_test(NAME driver_faults_test
  SOURCES driver_faults_test.cpp
  LIBS rover::live_run
  TIMEOUT 120
  LABEL slow
  USES rover_sim_app rover_bridge rover_test_commander)

# The vehicle over rover-sim as a second process against the in-process simulator, and
# its odometry's pose, scored from recordings (support/live_run.hpp). Closed-loop
# figures: slow, so the sanitizer stage leaves them out (their processes' code runs
# instrumented in driver_faults_test).
rover_stack_test(NAME closed_loop_dds_test
  SOURCES closed_loop_dds_test.cpp
  LIBS rover::live_run
  TIMEOUT 300
  LABEL slow
  USES rover_sim_app rover_bridge rover_test_commander rover_estimator_replay)
