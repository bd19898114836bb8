# Multi-process integration tests: the real executables as separate processes on
# a private DDS domain each. RESOURCE_LOCK keeps them from running at the same time
# (two cores: concurrent real-time loops would measure the machine, not the code).
add_executable(rover_test_commander test_commander.cpp)
target_link_libraries(rover_test_commander PRIVATE rover::dds rover::dds_cli)
set_target_properties(rover_test_commander PROPERTIES OUTPUT_NAME test_commander
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_test_commander)

set(ROVER_INTEGRATION_DEFS
  ROVER_VEHICLE_BIN="$<TARGET_FILE:rover_vehicle>"
  ROVER_TEST_COMMANDER_BIN="$<TARGET_FILE:rover_test_commander>"
  ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

rover_cc_test(NAME vehicle_failsafe_test
  SOURCES vehicle_failsafe_test.cpp
  LIBS rover::dds rover::test_support
  LABELS integration
  TIMEOUT 180
  RESOURCE_LOCK rover_stack)
target_compile_definitions(vehicle_failsafe_test PRIVATE ${ROVER_INTEGRATION_DEFS})
add_dependencies(vehicle_failsafe_test rover_vehicle rover_test_commander)

rover_cc_test(NAME log_level_test
  SOURCES log_level_test.cpp
  LIBS rover::dds rover::test_support
  LABELS integration
  TIMEOUT 120
  RESOURCE_LOCK rover_stack)
target_compile_definitions(log_level_test PRIVATE ${ROVER_INTEGRATION_DEFS})
add_dependencies(log_level_test rover_vehicle)

add_executable(rover_state_probe state_probe.cpp)
target_link_libraries(rover_state_probe PRIVATE rover::dds rover::dds_cli)
set_target_properties(rover_state_probe PROPERTIES OUTPUT_NAME state_probe
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_state_probe)
list(APPEND ROVER_INTEGRATION_DEFS ROVER_STATE_PROBE_BIN="$<TARGET_FILE:rover_state_probe>")

rover_cc_test(NAME scenarios_test
  SOURCES scenarios_test.cpp
  LIBS rover::dds rover::test_support
  LABELS integration
  TIMEOUT 240
  RESOURCE_LOCK rover_stack)
target_compile_definitions(scenarios_test PRIVATE ${ROVER_INTEGRATION_DEFS})
add_dependencies(scenarios_test rover_vehicle rover_test_commander rover_state_probe)

rover_cc_test(NAME stack_scenarios_test
  SOURCES stack_scenarios_test.cpp
  LIBS rover::dds rover::mcap rover::test_support nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300
  RESOURCE_LOCK rover_stack)
target_compile_definitions(stack_scenarios_test PRIVATE ${ROVER_INTEGRATION_DEFS}
  ROVER_OPERATOR_BIN="$<TARGET_FILE:rover_operator>"
  ROVER_BRIDGE_BIN="$<TARGET_FILE:rover_bridge>")
add_dependencies(stack_scenarios_test rover_vehicle rover_operator rover_bridge)

# rover-bridge on the running vehicle: split files each with the latched description;
# the ros2 profile decoded by Foxglove's ROS 2 decoders (tests/interop/mcap_reader/read_ros2.mjs).
rover_cc_test(NAME bridge_recording_test
  SOURCES bridge_recording_test.cpp
  LIBS rover::dds rover::mcap rover::test_support nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300
  RESOURCE_LOCK rover_stack)
target_compile_definitions(bridge_recording_test PRIVATE ${ROVER_INTEGRATION_DEFS}
  ROVER_BRIDGE_BIN="$<TARGET_FILE:rover_bridge>")
add_dependencies(bridge_recording_test rover_vehicle rover_bridge)

# ROS 2 standard outputs and TwistStamped (docs/ROS2.md); decodes the recording with
# tests/interop/mcap_reader/read_ros2_std.mjs (Node).
rover_cc_test(NAME ros2_outputs_test
  SOURCES ros2_outputs_test.cpp
  LIBS rover::dds rover::model rover::test_support nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 180
  RESOURCE_LOCK rover_stack)
target_compile_definitions(ros2_outputs_test PRIVATE ${ROVER_INTEGRATION_DEFS}
  ROVER_BRIDGE_BIN="$<TARGET_FILE:rover_bridge>")
add_dependencies(ros2_outputs_test rover_vehicle rover_bridge rover_test_commander)

# The event-driven command path on the real process with the DDS plant: a 1 kHz burst.
rover_cc_test(NAME event_path_integration_test
  SOURCES event_path_test.cpp
  LIBS rover::dds rover::test_support
  LABELS integration
  TIMEOUT 120
  RESOURCE_LOCK rover_stack)
target_compile_definitions(event_path_integration_test PRIVATE ${ROVER_INTEGRATION_DEFS})
add_dependencies(event_path_integration_test rover_vehicle)

# rt/rover/sim/truth (issue 15): the recorded gamma error (state joined with truth)
# against the vehicle's in-process figure; absent with --plant dds.
rover_cc_test(NAME sim_truth_test
  SOURCES sim_truth_test.cpp
  LIBS rover::dds rover::mcap rover::sim rover::test_support
  LABELS integration
  TIMEOUT 180
  RESOURCE_LOCK rover_stack)
target_compile_definitions(sim_truth_test PRIVATE ${ROVER_INTEGRATION_DEFS}
  ROVER_BRIDGE_BIN="$<TARGET_FILE:rover_bridge>")
add_dependencies(sim_truth_test rover_vehicle rover_bridge rover_test_commander)
