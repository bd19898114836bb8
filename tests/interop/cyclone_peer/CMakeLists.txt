# A peer on Eclipse Cyclone DDS (Debian's cyclonedds-dev): Cyclone's idlc compiles
# roverlink's IDL files as they are, the peer drives the vehicle over rt/cmd_vel and
# reads rt/rover/state.
find_package(CycloneDDS CONFIG QUIET)
if(NOT CycloneDDS_FOUND)
  message(WARNING "cyclonedds-dev not found: the Cyclone DDS interop test is not built")
  return()
endif()
idlc_generate(TARGET rover_cyclone_types
  FILES "${PROJECT_SOURCE_DIR}/idl/msg/geometry_msgs.idl" "${PROJECT_SOURCE_DIR}/idl/msg/rover_msgs.idl"
  DEFAULT_EXTENSIBILITY final)
add_executable(cyclone_peer cyclone_peer.c)
target_link_libraries(cyclone_peer PRIVATE rover_cyclone_types CycloneDDS::ddsc)
set_target_properties(cyclone_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

rover_cc_test(NAME interop_cyclone_test
  SOURCES cyclone_interop_test.cpp
  LIBS rover::test_support
  LABELS interop
  TIMEOUT 120
  RESOURCE_LOCK rover_stack)
if(TARGET interop_cyclone_test)
  target_compile_definitions(interop_cyclone_test PRIVATE
    ROVER_VEHICLE_BIN="$<TARGET_FILE:rover_vehicle>"
    ROVER_CYCLONE_PEER_BIN="$<TARGET_FILE:cyclone_peer>"
    ROVER_CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclone_loopback.xml")
  add_dependencies(interop_cyclone_test rover_vehicle cyclone_peer)
endif()
