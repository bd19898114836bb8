# rover-bridge across real processes: the recorder and player executables against a
# test publisher, the project's MCAP reader and the independent Node reader.
add_executable(bridge_test_publisher bridge_test_publisher.cpp)
target_link_libraries(bridge_test_publisher PRIVATE rover::dds rover::idl rover::common CLI11::CLI11)
rover_target_warnings(bridge_test_publisher)

# Camera-sized raw traffic for the recorder's throughput and memory measurements.
add_executable(blob_publisher blob_publisher.cpp)
target_link_libraries(blob_publisher PRIVATE rover::dds rover::common CLI11::CLI11)
rover_target_warnings(blob_publisher)

set(BRIDGE_TEST_DEFS
  ROVER_BRIDGE_EXE="$<TARGET_FILE:rover_bridge>"
  ROVER_BRIDGE_PUBLISHER="$<TARGET_FILE:bridge_test_publisher>"
  ROVER_BLOB_PUBLISHER="$<TARGET_FILE:blob_publisher>"
  ROVER_MCAP_NODE_READER_DIR="${CMAKE_SOURCE_DIR}/tests/interop/mcap_reader")

rover_cc_test(NAME bridge_test
  SOURCES bridge_test.cpp bridge_test_support.cpp
  LIBS rover::mcap rover::dds rover::idl rover::test_support nlohmann_json::nlohmann_json
  LABELS dds
  TIMEOUT 180)
if(TARGET bridge_test)
  target_compile_definitions(bridge_test PRIVATE ${BRIDGE_TEST_DEFS})
  add_dependencies(bridge_test rover_bridge bridge_test_publisher)
endif()

# Snapshot mode: SIGUSR1, a `rover-bridge snapshot` request, a kill while writing.
rover_cc_test(NAME bridge_snapshot_test
  SOURCES snapshot_test.cpp bridge_test_support.cpp
  LIBS rover::mcap rover::bridge_record rover::dds rover::idl rover::test_support nlohmann_json::nlohmann_json
  LABELS dds
  TIMEOUT 180)
if(TARGET bridge_snapshot_test)
  target_compile_definitions(bridge_snapshot_test PRIVATE ${BRIDGE_TEST_DEFS})
  add_dependencies(bridge_snapshot_test rover_bridge bridge_test_publisher blob_publisher)
endif()

# 10 kHz of state-sized messages for 10 s, zero loss (benchmark-style; numbers in
# docs/BENCHMARKS.md).
rover_cc_test(NAME bridge_slow_test
  SOURCES bridge_slow_test.cpp bridge_test_support.cpp
  LIBS rover::mcap rover::dds rover::idl rover::test_support nlohmann_json::nlohmann_json
  LABELS slow
  TIMEOUT 300)
if(TARGET bridge_slow_test)
  target_compile_definitions(bridge_slow_test PRIVATE ${BRIDGE_TEST_DEFS})
  add_dependencies(bridge_slow_test rover_bridge bridge_test_publisher)
endif()

# rover-bridge live with a real rover-vehicle and the Node Foxglove WebSocket client
# (tests/interop/ws_client). About 85 s; a stack test (rover_stack_test,
# cmake/RoverTesting.cmake: label integration, the rover_stack lock for its real-time loops).
rover_stack_test(NAME live_test
  SOURCES live_test.cpp
  LIBS rover::test_support nlohmann_json::nlohmann_json
  TIMEOUT 300
  USES rover_bridge)
if(TARGET live_test)
  target_compile_definitions(live_test PRIVATE
    ROVER_WS_CLIENT_DIR="${CMAKE_SOURCE_DIR}/tests/interop/ws_client")
  # nlohmann::json's string accessors trip GCC 12's -Wnull-dereference after inlining
  # (a false positive inside the header).
  target_compile_options(live_test PRIVATE -Wno-null-dereference)
endif()
