# DDS Security with the real executables and a keystore made by rover-keystore.
rover_cc_test(NAME secure_stack_test
  SOURCES secure_stack_test.cpp
  LIBS rover::dds rover::mcap rover::test_support
  LABELS integration
  TIMEOUT 300
  RESOURCE_LOCK rover_stack)
target_compile_definitions(secure_stack_test PRIVATE
  ROVER_KEYSTORE_BIN="$<TARGET_FILE:rover_keystore>"
  ROVER_VEHICLE_BIN="$<TARGET_FILE:rover_vehicle>"
  ROVER_OPERATOR_BIN="$<TARGET_FILE:rover_operator>"
  ROVER_BRIDGE_BIN="$<TARGET_FILE:rover_bridge>"
  ROVER_TEST_COMMANDER_BIN="$<TARGET_FILE:rover_test_commander>"
  ROVER_STATE_PROBE_BIN="$<TARGET_FILE:rover_state_probe>")
add_dependencies(secure_stack_test rover_keystore rover_vehicle rover_operator rover_bridge
  rover_test_commander rover_state_probe)
if(TARGET cyclone_peer)
  target_compile_definitions(secure_stack_test PRIVATE
    ROVER_CYCLONE_PEER_BIN="$<TARGET_FILE:cyclone_peer>"
    ROVER_CYCLONE_CONFIG="${PROJECT_SOURCE_DIR}/tests/interop/cyclone_peer/cyclone_loopback.xml")
  add_dependencies(secure_stack_test cyclone_peer)
endif()
